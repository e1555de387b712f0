// SPDX-License-Identifier: GPL-3.0-or-later
// The initial particles of a scene: lattices filling each body, masses,
// smoothing lengths, sections, boulders and velocities.
#include <algorithm>
#include <cmath>

#include "rubble/core/constants.hpp"
#include "rubble/core/random.hpp"
#include "rubble/hydro/lattice.hpp"
#include "models/step.hpp"
#include "scene_detail.hpp"

namespace rubble::hydro {

namespace {

using scene_detail::distance2;
using scene_detail::SphereGrid;

std::vector<Point> fill(const SceneBody& b, double dx) {
  Vec3 lo, hi;
  b.shape.bounds(lo, hi);
  Point plo{lo[0], lo[1], lo[2]}, phi{hi[0] + dx, hi[1] + dx, hi[2] + dx};
  auto pts = b.lattice == LatticeKind::hcp ? hcp_lattice(plo, phi, dx) : cubic_lattice(plo, phi, dx);
  // Macro-porous: only the boulders' particles.
  SphereGrid grid;
  for (const auto& [c, r] : b.boulders) grid.cell = std::max(grid.cell, 2 * r);
  for (std::size_t k = 0; k < b.boulders.size(); ++k) grid.add(b.boulders[k].first, k);
  auto in_boulder = [&](const Vec3& q) {
    return grid.any_near(q, [&](std::size_t k) {
      const auto& [c, r] = b.boulders[k];
      return distance2(q, c) <= r * r;
    });
  };
  std::vector<Point> inside;
  for (const auto& p : pts) {
    const Vec3 q{p[0], p[1], p[2]};
    if (b.shape.contains(q) && (b.boulders.empty() || in_boulder(q))) inside.push_back(p);
  }
  return inside;
}

double volume_per_particle(LatticeKind k, double dx) {
  return k == LatticeKind::hcp ? hcp_volume(dx) : cubic_volume(dx);
}
}  // namespace

Particles build_particles(const Scene& sc) {
  std::vector<Point> all;
  std::vector<double> mass, hs, rho, u;
  std::vector<Vec3> vel;
  std::vector<std::int32_t> mat, body;
  RandomStreams streams(sc.seed);
  for (std::size_t bi = 0; bi < sc.bodies.size(); ++bi) {
    const SceneBody& b = sc.bodies[bi];
    double dx = b.spacing;
    std::vector<Point> pts;
    if (dx < 0) {  // a particle count: adjust the spacing until the count matches within 2 %
      double target = -dx;
      Vec3 lo, hi;
      b.shape.bounds(lo, hi);
      dx = std::cbrt((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]) / target);
      for (int it = 0; it < 30; ++it) {
        pts = fill(b, dx);
        double ratio = pts.empty() ? 8.0 : static_cast<double>(pts.size()) / target;
        if (std::fabs(ratio - 1.0) < 0.02) break;
        dx *= std::cbrt(ratio);
      }
    } else {
      pts = fill(b, dx);
    }
    if (pts.empty())
      throw InputError(sc.file.string() + ": body '" + b.name + "' holds no particle at spacing " + std::to_string(dx) +
                       " m; reduce the spacing");
    const double volume = volume_per_particle(b.lattice, dx);
    const double h = sc.sph.eta * std::cbrt(volume);
    std::string purpose = "lattice_jitter/" + b.name;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      Point q = pts[k];
      if (b.jitter > 0) {
        auto r = streams.stream(purpose, k);
        for (auto& c : q) c += b.jitter * dx * r.uniform(-1.0, 1.0);
      }
      Vec3 rel{q[0] - b.shape.center[0], q[1] - b.shape.center[1], q[2] - b.shape.center[2]};
      const Vec3& w = b.angular_velocity;
      Vec3 v{b.velocity[0] + w[1] * rel[2] - w[2] * rel[1], b.velocity[1] + w[2] * rel[0] - w[0] * rel[2],
             b.velocity[2] + w[0] * rel[1] - w[1] * rel[0]};
      const double r = std::sqrt(rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]);
      if (b.radial_velocity != 0.0 && r > 0.0)
        for (int d = 0; d < 3; ++d) v[d] += b.radial_velocity * rel[d] / r;
      if (b.wave.amplitude != 0.0) {
        const auto& w = b.wave;
        const double s =
            std::sin(2.0 * constants::pi * (q[0] * w.direction[0] + q[1] * w.direction[1] + q[2] * w.direction[2]) /
                         w.wavelength +
                     w.phase);
        for (int d = 0; d < 3; ++d) v[d] += w.amplitude * w.polarisation[d] * s;
      }
      vel.push_back(v);
      std::size_t section = 0;  // the nearest section seed
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < b.section_seeds.size(); ++k) {
        const double d2 = distance2({q[0], q[1], q[2]}, b.section_seeds[k]);
        if (d2 < nearest) nearest = d2, section = k;
      }
      const bool sections = !b.section_seeds.empty();
      std::size_t material = sections && b.section_core_materials.empty() ? b.section_materials[section] : b.material;
      double density = b.density;
      if (b.shape.kind == ShapeKind::contact_binary) {  // the layer of the lattice point (inside the body)
        const Vec3& c = b.shape.center;
        switch (b.shape.binary.core_layer({pts[k][0] - c[0], pts[k][1] - c[1], pts[k][2] - c[2]})) {
          case ContactBinary::inner_core:
            material = sections ? b.section_core_materials[section][1] : b.inner_core_material;
            density = b.shape.binary.inner_density;
            break;
          case ContactBinary::core:
            material = sections ? b.section_core_materials[section][0] : b.core_material;
            density = b.shape.binary.core_density;
            break;
          default:
            break;
        }
      }
      all.push_back(q);
      mass.push_back(density * volume);
      hs.push_back(h);
      rho.push_back(density);
      u.push_back(b.energy);
      mat.push_back(static_cast<std::int32_t>(material));
      body.push_back(static_cast<std::int32_t>(bi));
    }
  }
  // Particles of periodic scenes must lie in the box (lattices are not wrapped).
  const auto& box = sc.sph.box;
  for (const auto& q : all)
    for (int d = 0; d < 3; ++d)
      if (box.periodic[d] && (q[static_cast<size_t>(d)] < box.lo[d] || q[static_cast<size_t>(d)] >= box.hi[d]))
        throw InputError(sc.file.string() + ": a body reaches outside the periodic box along axis " +
                         std::string(1, "xyz"[d]) + "; shrink it or enlarge [boundaries] box_min/box_max");
  const Layout layout = effects_of(sc.sph, scene_solids(sc)).layout();
  Particles p;
  p.resize(all.size(), layout);
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      p.var(X + d)[i] = all[i][static_cast<size_t>(d)];
      p.var(VX + d)[i] = vel[i][static_cast<size_t>(d)];
    }
    p.var(RHO)[i] = rho[i];
    p.var(U)[i] = u[i];
    p.var(H)[i] = hs[i];
    p.mass[i] = mass[i];
    p.id[i] = static_cast<std::int64_t>(i);
    p.material[i] = mat[i];
    p.body[i] = body[i];
  }
  // Solid variables: S = 0, the initial damage, alpha0 of each particle's
  // material. Weibull flaws per body, or per part of a body whose materials
  // differ in their flaw distribution (a contact binary's layers; random
  // sections share theirs).
  const std::size_t n = p.n;
  std::vector<FlawBody> flaw_bodies;
  for (std::size_t i = 0; i < n; ++i) {
    const SceneMaterial& m = sc.materials[static_cast<std::size_t>(p.material[i])];
    const SolidModel& s = m.solid;
    const models::ProjectPoint at{p, i, s, m.eos, p.var(RHO)[i], p.state.data(), nullptr};
    if (s.fracture) std::visit([&](const auto& model) { models::initialise(model, at); }, *s.fracture);
    if (s.porosity) std::visit([&](const auto& model) { models::initialise(model, at); }, *s.porosity);
  }
  for (std::size_t bi = 0; bi < sc.bodies.size(); ++bi) {
    const std::size_t first = flaw_bodies.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (p.body[i] != static_cast<std::int32_t>(bi)) continue;
      const Weibull* w = sc.materials[static_cast<std::size_t>(p.material[i])].solid.flaws();
      if (!w) continue;
      auto it = std::find_if(flaw_bodies.begin() + static_cast<std::ptrdiff_t>(first), flaw_bodies.end(),
                             [&](const FlawBody& f) {
                               return f.model->weibull_k == w->weibull_k && f.model->weibull_m == w->weibull_m &&
                                      f.model->flaws_per_particle == w->flaws_per_particle;
                             });
      if (it == flaw_bodies.end()) {  // the body's first part keeps the body's stream
        const std::size_t part = flaw_bodies.size() - first;
        flaw_bodies.push_back({w, {}, 0.0, bi + part * sc.bodies.size()});
        it = flaw_bodies.end() - 1;
      }
      it->members.push_back(i);
      it->volume += p.mass[i] / p.var(RHO)[i];
    }
  }
  if (!flaw_bodies.empty()) seed_flaws(flaw_bodies, sc.seed, p);
  p.sort_along_curve();
  return p;
}

std::vector<SolidModel> scene_solids(const Scene& sc) {
  std::vector<SolidModel> s;
  for (const auto& m : sc.materials) s.push_back(m.solid);
  return s;
}

Sph make_sph(const Scene& sc) { return Sph(sc.sph, scene_eos(sc), scene_solids(sc)); }

std::vector<EquationOfState> scene_eos(const Scene& sc) {
  std::vector<EquationOfState> eos;
  for (const auto& m : sc.materials) eos.push_back(m.eos);
  return eos;
}

namespace {

// A long cylinder (plane strain: the box is periodic along its axis)
// spinning at omega about its axis, in its elastic equilibrium (Timoshenko &
// Goodier 1970, section 32, with nu -> nu/(1-nu) for plane strain), for a
// bore of radius a (0: solid) and an outer radius b:
//   sigma_r     = rho w^2 (3 - 2 nu)/(8 (1 - nu)) (b^2 + a^2 - a^2 b^2/r^2 - r^2)
//   sigma_theta = rho w^2 / (8 (1 - nu)) ((3 - 2 nu)(b^2 + a^2 + a^2 b^2/r^2) - (1 + 2 nu) r^2)
//   sigma_z     = nu (sigma_r + sigma_theta)
// with nu from the EOS's bulk modulus K = rho dp/drho at the body's state
// and the strength model's shear modulus. Each particle gets the deviator
// S = sigma + P I and the density at which the EOS gives P = -tr(sigma)/3
// at its energy; its mass follows the density (its volume is kept).
void apply_spin_equilibrium(const Scene& sc, std::size_t bi, Particles& p) {
  const SceneBody& b = sc.bodies[bi];
  const int a = b.shape.axis;
  const std::string where = sc.file.string() + ": [bodies." + b.name + "] initial_stress = \"spin_equilibrium\": ";
  const auto& box = sc.sph.box;
  const char* axis = a == 0 ? "x" : a == 1 ? "y" : "z";
  if (!box.periodic[a] || b.shape.height < (box.hi[a] - box.lo[a]) * (1 - 1e-12))
    throw InputError(where + "the solution holds for a long cylinder (plane strain): make the box periodic along " +
                     axis + " ([boundaries] periodic_" + axis + " = true) and the cylinder's height span it");
  const std::size_t mi = b.material;
  const EquationOfState& eos = sc.materials[mi].eos;
  const SolidModel& solid = sc.materials[mi].solid;
  const EosState ref = evaluate(eos, b.density, b.energy);
  const double K = b.density * ref.dp_drho, mu = solid.shear_modulus;
  if (!(K > 0) || !(mu > 0))
    throw InputError(where + "material '" + sc.materials[mi].name +
                     "' needs a positive bulk modulus (from its EOS) and " + "shear modulus");
  const double nu = (3 * K - 2 * mu) / (2 * (3 * K + mu));
  const double w = b.angular_velocity[a], rw2 = b.density * w * w;
  const double R2 = b.shape.radius * b.shape.radius, a2 = b.shape.inner_radius * b.shape.inner_radius;
  const int st = p.layout[Field::stress];
  for (std::size_t i = 0; i < p.n; ++i) {
    if (p.body[i] != static_cast<std::int32_t>(bi)) continue;
    Vec3 e_r{0, 0, 0};
    for (int d = 0; d < 3; ++d)
      if (d != a) e_r[d] = p.var(X + d)[i] - b.shape.center[d];
    const double r = std::sqrt(e_r[0] * e_r[0] + e_r[1] * e_r[1] + e_r[2] * e_r[2]);
    if (r > 0)
      for (auto& c : e_r) c /= r;
    else e_r[(a + 1) % 3] = 1.0;
    Vec3 e_a{0, 0, 0};
    e_a[a] = 1.0;
    const Vec3 e_t{e_a[1] * e_r[2] - e_a[2] * e_r[1], e_a[2] * e_r[0] - e_a[0] * e_r[2],
                   e_a[0] * e_r[1] - e_a[1] * e_r[0]};
    const double r2 = r * r, bore = r > 0 ? a2 * R2 / r2 : 0.0;
    const double s_r = rw2 * (3 - 2 * nu) / (8 * (1 - nu)) * (R2 + a2 - bore - r2);
    const double s_t = rw2 / (8 * (1 - nu)) * ((3 - 2 * nu) * (R2 + a2 + bore) - (1 + 2 * nu) * r2);
    const double s_z = nu * (s_r + s_t);
    auto sigma = [&](int m, int n) { return s_r * e_r[m] * e_r[n] + s_t * e_t[m] * e_t[n] + s_z * e_a[m] * e_a[n]; };
    const double P = -(s_r + s_t + s_z) / 3.0;
    p.var(st)[i] = sigma(0, 0) + P;
    p.var(st + 1)[i] = sigma(1, 1) + P;
    p.var(st + 2)[i] = sigma(0, 1);
    p.var(st + 3)[i] = sigma(0, 2);
    p.var(st + 4)[i] = sigma(1, 2);
    double rho;
    try {
      rho = density_at_pressure(eos, p.var(U)[i], P, p.var(RHO)[i]);
    } catch (const std::invalid_argument& e) {
      throw InputError(where + e.what() + " (material '" + sc.materials[mi].name + "')");
    }
    p.mass[i] *= rho / p.var(RHO)[i];
    p.var(RHO)[i] = rho;
  }
}

}  // namespace

Particles initial_particles(const Scene& sc, Sph& sph) {
  Particles p = build_particles(sc);
  for (std::size_t bi = 0; bi < sc.bodies.size(); ++bi)
    if (sc.bodies[bi].spin_equilibrium) apply_spin_equilibrium(sc, bi, p);
  if (sc.initial_density_summation) {
    auto rho = sph.summed_density(p, p.state.data());
    std::copy(rho.begin(), rho.end(), p.var(RHO));
  }
  for (std::size_t i = 0; i < p.n; ++i) {
    const SceneBody& b = sc.bodies[static_cast<std::size_t>(p.body[i])];
    if (std::isnan(b.pressure)) continue;
    const std::size_t m = static_cast<std::size_t>(p.material[i]);
    try {
      p.var(U)[i] = energy_at_pressure(sc.materials[m].eos, p.var(RHO)[i], b.pressure);
    } catch (const std::invalid_argument& e) {
      throw InputError(sc.file.string() + ": [bodies." + b.name + "] pressure: " + e.what() + " (material '" +
                       sc.materials[m].name + "'); give the initial 'energy' instead");
    }
  }
  return p;
}

}  // namespace rubble::hydro
