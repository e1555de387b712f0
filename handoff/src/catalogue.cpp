// SPDX-License-Identifier: GPL-3.0-or-later
// Fragment catalogue, statistics (tabulated CDFs and their sampler),
// momentum transfer β, N-body bodies, and the files.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "rubble/core/error.hpp"
#include "rubble/core/log.hpp"
#include "rubble/handoff/handoff.hpp"

namespace rubble::handoff {

using Vec = Eigen::Vector3d;

namespace {
Vec at(const std::vector<double>& a, std::size_t i) { return Vec(a[3 * i], a[3 * i + 1], a[3 * i + 2]); }

// Empirical CDF of the values: increasing distinct values, the fraction at or
// below each.
formats::Distribution ecdf(std::string name, std::string units, std::vector<double> values, std::string description) {
  formats::Distribution d{std::move(name), std::move(units), {}, {}, std::move(description)};
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double c = static_cast<double>(k + 1) / n;
    if (!d.values.empty() && values[k] == d.values.back()) d.cdf.back() = c;
    else d.values.push_back(values[k]), d.cdf.push_back(c);
  }
  return d;
}
}  // namespace

std::vector<Fragment> catalogue(const Particles& p, const std::vector<std::int64_t>& frag, std::size_t count) {
  std::vector<Fragment> f(count);
  std::vector<std::map<std::int32_t, double>> by_material(count);
  for (std::size_t i = 0; i < p.size(); ++i) {
    Fragment& g = f[static_cast<std::size_t>(frag[i])];
    g.mass += p.m[i];
    g.volume += p.m[i] / p.rho[i];
    g.members += 1;
    g.mean_damage += p.m[i] * (p.damage.empty() ? 0.0 : p.damage[i]);
    for (int d = 0; d < 3; ++d) g.x[d] += p.m[i] * p.x[3 * i + d], g.v[d] += p.m[i] * p.v[3 * i + d];
    by_material[static_cast<std::size_t>(frag[i])][p.material[i]] += p.m[i];
  }
  for (std::size_t k = 0; k < count; ++k) {
    Fragment& g = f[k];
    for (int d = 0; d < 3; ++d) g.x[d] /= g.mass, g.v[d] /= g.mass;
    g.mean_damage /= g.mass;
    g.radius = std::cbrt(3 * g.volume / (4 * M_PI));  // mass over bulk density, as one sphere
    for (const auto& [mat, m] : by_material[k])
      if (m > g.material_fraction * g.mass) g.material = mat, g.material_fraction = m / g.mass;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    Fragment& g = f[static_cast<std::size_t>(frag[i])];
    const Vec r = at(p.x, i) - Vec(g.x[0], g.x[1], g.x[2]), u = at(p.v, i) - Vec(g.v[0], g.v[1], g.v[2]);
    const Vec l = p.m[i] * r.cross(u);
    for (int d = 0; d < 3; ++d) g.L[d] += l[d];
    const double r2 = r.squaredNorm();
    g.inertia[0] += p.m[i] * (r2 - r.x() * r.x());
    g.inertia[1] += p.m[i] * (r2 - r.y() * r.y());
    g.inertia[2] += p.m[i] * (r2 - r.z() * r.z());
    g.inertia[3] -= p.m[i] * r.x() * r.y();
    g.inertia[4] -= p.m[i] * r.x() * r.z();
    g.inertia[5] -= p.m[i] * r.y() * r.z();
  }
  for (auto& g : f) {
    Eigen::Matrix3d I;
    I << g.inertia[0], g.inertia[3], g.inertia[4], g.inertia[3], g.inertia[1], g.inertia[5], g.inertia[4], g.inertia[5],
        g.inertia[2];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I, Eigen::EigenvaluesOnly);
    for (int d = 0; d < 3; ++d) g.principal[d] = es.eigenvalues()[d];
  }
  return f;
}

Beta momentum_transfer(const Particles& p, const BetaInput& in, double G) {
  Beta b;
  Vec P = Vec::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) P += p.m[i] * at(p.v, i);
  if (!(P.norm() > 0))
    throw InputError(
        "momentum transfer: the particles carry no net momentum (β needs the target at rest before the impact, so that "
        "the total momentum is the impactor's)");
  const Vec e = P.normalized();
  // the target: its particles' mass, volume-equivalent radius and centre of
  // mass; by default the body with the most mass
  std::int32_t target = in.target_body;
  if (target < 0) {
    std::map<std::int32_t, double> mass;
    for (std::size_t i = 0; i < p.size(); ++i) mass[p.body[i]] += p.m[i];
    double best = -1;
    for (const auto& [body, m] : mass)
      if (m > best) best = m, target = body;
  }
  b.target_body = target;
  double M = 0, V = 0;
  Vec C = Vec::Zero();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.body[i] == target) M += p.m[i], V += p.m[i] / p.rho[i], C += p.m[i] * at(p.x, i);
  if (in.target_mass > 0) {
    b.target_mass = in.target_mass;
  } else {
    if (!(M > 0))
      throw InputError("momentum transfer: no particle belongs to target body " + std::to_string(target) +
                       " (choose it with --target-body, or give --target-mass and --target-radius)");
    b.target_mass = M;
  }
  const Vec centre = M > 0 && !in.has_centre ? Vec(C / M) : Vec(in.centre[0], in.centre[1], in.centre[2]);
  const double R = in.target_radius > 0 ? in.target_radius : std::cbrt(3 * V / (4 * M_PI));
  b.target_radius = R;
  Vec n_in = -Vec(in.normal[0], in.normal[1], in.normal[2]);
  if (!(n_in.norm() > 0)) n_in = e;
  n_in.normalize();
  if (!(std::fabs(P.dot(n_in)) > 1e-9 * P.norm()))
    throw InputError(
        "momentum transfer: the surface normal is perpendicular to the impactor's momentum (beta_n "
        "would divide by zero); give the normal of the struck surface");
  Vec pe = Vec::Zero();
  std::vector<double> momenta;
  std::vector<std::pair<double, double>> by_speed;  // (speed, momentum) of each escaping particle
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec r = at(p.x, i) - centre, v = at(p.v, i);
    const double dist = r.norm();
    // ejecta (Rutz n.d. section 4.4): outside the target, moving away from it
    // and back against the impact direction, faster than the escape speed
    if (dist <= R || r.dot(v) <= 0 || v.dot(e) >= 0) continue;
    if (v.squaredNorm() <= 2 * G * b.target_mass / dist) continue;  // Rutz n.d. eq. 34
    pe += p.m[i] * v;
    b.escaping_mass += p.m[i];
    ++b.escaping;
    momenta.push_back(p.m[i] * v.norm());
    by_speed.emplace_back(v.norm(), p.m[i] * v.norm());
  }
  for (int d = 0; d < 3; ++d) b.impactor_momentum[d] = P[d], b.ejecta_momentum[d] = pe[d];
  const Vec dp = P - pe;  // what the target keeps
  b.beta = dp.dot(e) / P.norm();
  b.beta_normal = dp.dot(n_in) / P.dot(n_in);
  b.delta_v = dp.dot(e) / b.target_mass;
  // Lorenz curve: particles sorted by momentum, cumulative share of the total
  std::sort(momenta.begin(), momenta.end());
  double total = 0;
  for (double q : momenta) total += q;
  b.lorenz = {"ejecta_momentum_lorenz",
              "1",
              {},
              {},
              "Lorenz curve of the escaping ejecta: value = fraction of the particles (by increasing momentum), "
              "cdf = their share of the ejecta momentum"};
  double run = 0;
  for (std::size_t k = 0; k < momenta.size(); ++k) {
    run += momenta[k];
    b.lorenz.values.push_back(static_cast<double>(k + 1) / static_cast<double>(momenta.size()));
    b.lorenz.cdf.push_back(total > 0 ? run / total : 0.0);
  }
  if (!b.lorenz.cdf.empty()) b.lorenz.cdf.back() = 1.0;
  // cumulative momentum distribution: the share of the ejecta momentum
  // carried by particles up to each speed
  std::sort(by_speed.begin(), by_speed.end());
  b.momentum_by_speed = {"ejecta_momentum_speed",
                         "m/s",
                         {},
                         {},
                         "cumulative ejecta momentum: value = speed, cdf = share of the escaping momentum carried by "
                         "particles at or below that speed"};
  run = 0;
  for (const auto& [speed, q] : by_speed) {
    run += q;
    const double c = total > 0 ? run / total : 0.0;
    if (!b.momentum_by_speed.values.empty() && speed == b.momentum_by_speed.values.back())
      b.momentum_by_speed.cdf.back() = c;
    else b.momentum_by_speed.values.push_back(speed), b.momentum_by_speed.cdf.push_back(c);
  }
  if (!b.momentum_by_speed.cdf.empty()) b.momentum_by_speed.cdf.back() = 1.0;
  return b;
}

std::vector<formats::Distribution> statistics(const std::vector<Fragment>& f, const double axis[3]) {
  std::vector<formats::Distribution> out;
  if (f.empty()) return out;
  std::vector<double> radius, s_lr, s_cm, cosine;
  double M = 0;
  Vec Vcm = Vec::Zero();
  for (const auto& g : f) M += g.mass, Vcm += g.mass * Vec(g.v[0], g.v[1], g.v[2]);
  Vcm /= M;
  const Vec vlr(f[0].v[0], f[0].v[1], f[0].v[2]);
  Vec e(axis[0], axis[1], axis[2]);
  if (e.norm() > 0) e.normalize();
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Vec v(f[k].v[0], f[k].v[1], f[k].v[2]);
    radius.push_back(f[k].radius);
    if (k > 0) s_lr.push_back((v - vlr).norm());
    s_cm.push_back((v - Vcm).norm());
    if (e.norm() > 0 && (v - Vcm).norm() > 0) cosine.push_back((v - Vcm).normalized().dot(e));
  }
  out.push_back(ecdf("size", "m", radius, "fragment radius: fraction of the fragments with radius <= value"));
  if (!s_lr.empty())
    out.push_back(ecdf("speed_largest_remnant", "m/s", s_lr,
                       "speed relative to the largest remnant: fraction of the other fragments at or below value"));
  out.push_back(ecdf("speed_centre_of_mass", "m/s", s_cm,
                     "speed relative to the system's centre of mass: fraction of the fragments at or below value"));
  if (!cosine.empty())
    out.push_back(ecdf("direction_cosine", "1", cosine,
                       "cosine of the angle between the velocity relative to the centre of mass and the impact "
                       "direction: fraction of the fragments at or below value"));
  return out;
}

double sample(const formats::Distribution& d, double u) {
  if (d.values.empty()) throw std::invalid_argument("sample: empty distribution '" + d.name + "'");
  if (u <= d.cdf.front()) return d.values.front();
  const auto it = std::lower_bound(d.cdf.begin(), d.cdf.end(), u);
  if (it == d.cdf.end()) return d.values.back();
  const std::size_t k = static_cast<std::size_t>(it - d.cdf.begin());
  const double c0 = d.cdf[k - 1], c1 = d.cdf[k];
  const double t = c1 > c0 ? (u - c0) / (c1 - c0) : 1.0;
  return d.values[k - 1] + t * (d.values[k] - d.values[k - 1]);
}

}  // namespace rubble::handoff
