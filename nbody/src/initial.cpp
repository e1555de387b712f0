// SPDX-License-Identifier: GPL-3.0-or-later
// The N-body initial conditions a scene's [initial] table asks for: a
// Plummer sphere, a uniform cloud, a rubble pile, a Kepler pair.
#include <algorithm>
#include <cmath>
#include <vector>

#include "rubble/core/random.hpp"
#include "rubble/core/units.hpp"
#include "rubble/nbody/nbody.hpp"

namespace rubble::nbody {

namespace {
double sphere_radius(double mass, double rho) { return std::cbrt(3 * mass / (4 * M_PI * rho)); }

void isotropic(RandomStream& r, double len, double out[3]) {
  const double ct = r.uniform(-1, 1), ph = r.uniform(0, 2 * M_PI), st = std::sqrt(1 - ct * ct);
  out[0] = len * st * std::cos(ph);
  out[1] = len * st * std::sin(ph);
  out[2] = len * ct;
}

void to_centre_of_mass(Bodies& b) {
  double M = 0, X[3] = {0, 0, 0}, V[3] = {0, 0, 0};
  for (std::size_t i = 0; i < b.size(); ++i) {
    M += b.m[i];
    for (int d = 0; d < 3; ++d) X[d] += b.m[i] * b.x[3 * i + d], V[d] += b.m[i] * b.v[3 * i + d];
  }
  if (!(M > 0)) return;
  for (std::size_t i = 0; i < b.size(); ++i)
    for (int d = 0; d < 3; ++d) b.x[3 * i + d] -= X[d] / M, b.v[3 * i + d] -= V[d] / M;
}

// Random points in a sphere with no two closer than 2 r (dart throwing on a
// hash grid of cell 2 r).
std::vector<double> non_overlapping(std::size_t n, double R, double r, RandomStream& rs) {
  const double cell = 2 * r;
  auto key = [&](double p) { return static_cast<std::int64_t>(std::floor(p / cell)); };
  auto hash = [&](std::int64_t a, std::int64_t b, std::int64_t c) {
    return (a * 73856093) ^ (b * 19349663) ^ (c * 83492791);
  };
  std::unordered_multimap<std::int64_t, std::size_t> grid;
  grid.reserve(2 * n);
  std::vector<double> x;
  x.reserve(3 * n);
  std::size_t tries = 0;
  while (x.size() < 3 * n) {
    if (++tries > 200 * n + 1000)
      throw InputError("cannot place " + std::to_string(n) + " non-overlapping bodies of radius " + std::to_string(r) +
                       " m in a sphere of radius " + std::to_string(R) +
                       " m: lower the count or the body density's filling factor");
    double p[3];
    do {
      for (double& c : p) c = rs.uniform(-R + r, R - r);
    } while (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] > (R - r) * (R - r));
    const std::int64_t k[3] = {key(p[0]), key(p[1]), key(p[2])};
    bool ok = true;
    for (std::int64_t a = -1; a <= 1 && ok; ++a)
      for (std::int64_t b = -1; b <= 1 && ok; ++b)
        for (std::int64_t c = -1; c <= 1 && ok; ++c) {
          auto range = grid.equal_range(hash(k[0] + a, k[1] + b, k[2] + c));
          for (auto it = range.first; it != range.second; ++it) {
            const double* q = &x[3 * it->second];
            const double d2 =
                (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
            if (d2 < cell * cell) {
              ok = false;
              break;
            }
          }
        }
    if (!ok) continue;
    grid.emplace(hash(k[0], k[1], k[2]), x.size() / 3);
    x.insert(x.end(), p, p + 3);
  }
  return x;
}
}  // namespace

Bodies plummer_sphere(std::size_t n, double M, double a, double rho, double G, std::uint64_t seed) {
  auto rs = RandomStreams(seed).stream("nbody-plummer");
  Bodies b;
  const double m = M / static_cast<double>(n), rb = sphere_radius(m, rho);
  for (std::size_t i = 0; i < n; ++i) {
    // radius from the cumulative mass, cut at 10 a (Aarseth, Hénon & Wielen 1974)
    double rad;
    do {
      rad = a / std::sqrt(std::pow(rs.uniform(1e-10, 1.0), -2.0 / 3.0) - 1.0);
    } while (rad > 10 * a);
    double q, g;  // speed in units of the escape speed, by rejection from q² (1 - q²)^3.5
    do {
      q = rs.uniform();
      g = rs.uniform(0, 0.1);
    } while (g > q * q * std::pow(1 - q * q, 3.5));
    const double vesc = std::sqrt(2 * G * M / a) * std::pow(1 + rad * rad / (a * a), -0.25);
    double pos[3], vel[3];
    isotropic(rs, rad, pos);
    isotropic(rs, q * vesc, vel);
    b.add(pos, vel, m, rb, static_cast<std::int64_t>(i));
  }
  to_centre_of_mass(b);
  return b;
}

Bodies uniform_cloud(std::size_t n, double M, double R, double rho, double sigma, double omega, std::uint64_t seed) {
  auto rs = RandomStreams(seed).stream("nbody-cloud");
  const double m = M / static_cast<double>(n), rb = sphere_radius(m, rho);
  auto x = non_overlapping(n, R, rb, rs);
  Bodies b;
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = &x[3 * i];
    double vel[3] = {sigma * rs.normal() - omega * p[1], sigma * rs.normal() + omega * p[0], sigma * rs.normal()};
    b.add(p, vel, m, rb, static_cast<std::int64_t>(i));
  }
  to_centre_of_mass(b);
  return b;
}

Bodies rubble_pile(double R, double rb, double rho, double jitter, std::uint64_t seed) {
  auto rs = RandomStreams(seed).stream("nbody-pile");
  const double gap = 0.02, d = 2 * rb * (1 + gap);  // neighbour distance on the lattice
  const double m = rho * 4.0 / 3.0 * M_PI * rb * rb * rb;
  Bodies b;
  const int k = static_cast<int>(std::ceil(R / d)) + 2;
  std::int64_t next = 0;
  for (int iz = -2 * k; iz <= 2 * k; ++iz)
    for (int iy = -2 * k; iy <= 2 * k; ++iy)
      for (int ix = -k; ix <= k; ++ix) {
        // hexagonal close packing: rows offset by half a spacing, layers ABAB
        const double px = d * (ix + 0.5 * ((iy + iz) & 1));
        const double py = d * std::sqrt(3.0) / 2 * (iy + ((iz & 1) ? 1.0 / 3.0 : 0.0));
        const double pz = d * std::sqrt(6.0) / 3 * iz;
        if (px * px + py * py + pz * pz > (R - rb) * (R - rb)) continue;
        double off[3];
        isotropic(rs, jitter * gap * rb * std::cbrt(rs.uniform()), off);
        const double pos[3] = {px + off[0], py + off[1], pz + off[2]}, vel[3] = {0, 0, 0};
        b.add(pos, vel, m, rb, next++);
      }
  to_centre_of_mass(b);
  return b;
}

Bodies kepler_pair(double m1, double m2, double r1, double r2, double a, double e, double G) {
  const double M = m1 + m2, rp = a * (1 - e), vp = std::sqrt(G * M * (1 + e) / (a * (1 - e)));
  Bodies b;
  const double x1[3] = {-m2 / M * rp, 0, 0}, v1[3] = {0, -m2 / M * vp, 0};
  const double x2[3] = {m1 / M * rp, 0, 0}, v2[3] = {0, m1 / M * vp, 0};
  b.add(x1, v1, m1, r1, 0);
  b.add(x2, v2, m2, r2, 1);
  return b;
}

Bodies initial_bodies(config::Table root, double G) {
  auto t = root.table("initial");
  const std::uint64_t seed = static_cast<std::uint64_t>(root.get_or<std::int64_t>("seed", 1));
  const std::string kind = t.choice("kind", {"plummer", "uniform_cloud", "rubble_pile", "kepler"});
  if (kind == "kepler") {
    const double m1 = t.quantity("mass", units::mass), m2 = t.quantity_or("mass2", units::mass, m1);
    const double r1 = t.quantity("body_radius", units::length), r2 = t.quantity_or("body_radius2", units::length, r1);
    const double a = t.quantity("semi_major_axis", units::length), e = t.get_or<double>("eccentricity", 0.0);
    if (!(e >= 0 && e < 1)) t.fail("eccentricity", "must be in [0, 1) for a bound orbit");
    return kepler_pair(m1, m2, r1, r2, a, e, G);
  }
  const double rho = t.quantity("body_density", units::density);
  const double R = t.quantity("radius", units::length);
  if (kind == "rubble_pile")
    return rubble_pile(R, t.quantity("body_radius", units::length), rho, t.get_or<double>("jitter", 0.5), seed);
  const auto n = static_cast<std::size_t>(t.get<std::int64_t>("n"));
  if (n < 1) t.fail("n", "must be at least 1");
  const double M = t.quantity("mass", units::mass);
  if (kind == "plummer") return plummer_sphere(n, M, R, rho, G, seed);
  return uniform_cloud(n, M, R, rho, t.quantity_or("velocity_dispersion", units::velocity, 0.0),
                       t.quantity_or("rotation", units::frequency, 0.0), seed);
}

}  // namespace rubble::nbody
