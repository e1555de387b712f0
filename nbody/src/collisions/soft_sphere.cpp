// SPDX-License-Identifier: GPL-3.0-or-later
// Collision model "soft" (collisions/soft_sphere.hpp): its keys, the
// contact forces, the cohesive springs and the step its contacts allow.
#include "rubble/nbody/collisions/soft_sphere.hpp"

#include <algorithm>
#include <cmath>

#include "../detail.hpp"
#include "rubble/core/error.hpp"

namespace rubble::nbody {

using detail::add;
using detail::get;

std::vector<KeyDoc> SoftSphere::keys() {
  std::vector<KeyDoc> v = describe<SoftSphere>(soft_sphere_params);
  v.push_back({"cohesion", "bool", "false"});
  for (auto& k : describe<CohesiveSprings>(cohesive_spring_params)) v.push_back(k);
  return v;
}

SoftSphere SoftSphere::read(const config::Table& t) {
  SoftSphere m = read_params<SoftSphere>(t, soft_sphere_params, nullptr);
  if (!(m.youngs_modulus > 0)) t.fail("youngs_modulus", "must be positive");
  if (!(m.restitution_normal >= 0 && m.restitution_normal <= 1)) t.fail("restitution_normal", "must be in [0, 1]");
  if (!(m.friction >= 0)) t.fail("friction", "must not be negative");
  if (!(m.tangential_stiffness >= 0)) t.fail("tangential_stiffness", "must not be negative");
  if (t.get_or<bool>("cohesion", false)) {
    m.cohesion = read_params<CohesiveSprings>(t, cohesive_spring_params, nullptr);
    const CohesiveSprings& c = *m.cohesion;
    if (!(c.youngs_modulus > 0)) t.fail("cohesion_youngs_modulus", "must be positive");
    if (!(c.max_strain > 0)) t.fail("cohesion_max_strain", "must be positive");
    if (!(c.damping >= 0)) t.fail("cohesion_damping", "must not be negative");
    if (!(c.range >= 1)) t.fail("cohesion_range", "must be at least 1 (bodies in contact)");
  }
  return m;
}

// gamma = 2 zeta sqrt(mu k), zeta = -ln e / sqrt(pi^2 + ln^2 e) (e.g.
// Schwartz, Richardson & Michel 2012).
double dashpot_damping(double e, double mu, double k) {
  if (e >= 1) return 0.0;
  const double l = std::log(std::max(e, 1e-12));
  return 2 * (-l / std::sqrt(M_PI * M_PI + l * l)) * std::sqrt(mu * k);
}

namespace {
std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) ^ static_cast<std::uint64_t>(b);
}
}  // namespace

// Springs between the bodies in contact now (within range x (r_i + r_j)).
void System::make_springs(const CohesiveSprings& c) {
  std::vector<double> reach(b_.size());
  for (std::size_t i = 0; i < b_.size(); ++i) reach[i] = 0.5 * c.range * 2 * b_.r[i];
  octree::Octree t;
  t.build(b_.x, {}, {}, reach);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  t.close_pairs(pairs);
  for (const auto& [i, j] : pairs) {
    const double L0 = (get(b_.x, j) - get(b_.x, i)).norm();
    if (!(L0 > 0)) continue;
    const double rc = std::min(b_.r[i], b_.r[j]);
    const double k = c.youngs_modulus * M_PI * rc * rc / L0;
    const double mu = b_.m[i] * b_.m[j] / (b_.m[i] + b_.m[j]);
    contacts_->springs.push_back({i, j, L0, k, 2 * c.damping * std::sqrt(mu * k)});
  }
}

// Soft-sphere contacts: a linear spring-dashpot along the normal and a
// tangential spring limited by Coulomb friction (Cundall & Strack 1979, as in
// pkdgrav's soft-sphere code, Schwartz et al. 2012), plus cohesive springs.
// `dt` advances the tangential springs (0 for the first evaluation). The
// energy the model removes besides the dashpots' work (counted in the kicks)
// goes to the dissipated energy here: a tangential spring's energy lost when
// it is turned into the new tangent plane, cut back to the Coulomb limit
// (friction) or released when its contact ends, and a cohesive spring's
// energy when it breaks.
void System::contact_forces(const SoftSphere& cs, double dt) {
  Contacts& C = *contacts_;
  const std::size_t n = b_.size();
  // the gravity tree of these positions, or a fresh one without gravity
  if (s_.gravity != GravityMethod::tree) tree_.build(b_.x, {}, {}, b_.r);
  else tree_.set_reach(b_.r);
  tree_.close_pairs(C.pairs);
  std::unordered_map<std::uint64_t, Contacts::Tangential> next;
  next.reserve(C.pairs.size());
  C.elastic = 0;
  C.dampers.clear();
  auto apply = [&](std::uint32_t i, std::uint32_t j, const Vec& Fj, const Vec& si, const Vec& sj) {
    add(a_, j, Fj / b_.m[j]);
    add(a_, i, -Fj / b_.m[i]);
    add(alpha_, j, sj.cross(Fj) / (inertia_factor * b_.m[j] * b_.r[j] * b_.r[j]));
    add(alpha_, i, si.cross(-Fj) / (inertia_factor * b_.m[i] * b_.r[i] * b_.r[i]));
  };
  for (const auto& [i, j] : C.pairs) {
    const Vec d = get(b_.x, j) - get(b_.x, i);
    const double dist = d.norm(), R = b_.r[i] + b_.r[j];
    if (!(dist > 0) || dist >= R) continue;
    const Vec nrm = d / dist;
    const double overlap = R - dist, ai = dist * b_.r[i] / R, aj = dist - ai;
    const Vec si = ai * nrm, sj = -aj * nrm;
    const Vec u = (get(b_.v, j) + get(b_.w, j).cross(sj)) - (get(b_.v, i) + get(b_.w, i).cross(si));
    const double un = u.dot(nrm);
    const Vec ut = u - un * nrm;
    const double mu = b_.m[i] * b_.m[j] / (b_.m[i] + b_.m[j]);
    const double kn = cs.youngs_modulus * b_.r[i] * b_.r[j] / R, kt = cs.tangential_stiffness * kn;
    // the classical linear model: the dashpot may pull briefly at the end of
    // the contact, which makes the restitution exactly eps_n (clamping the
    // force at zero would raise it, Schwager & Pöschel 2007)
    const double cn = dashpot_damping(cs.restitution_normal, mu, kn);
    const double fn = kn * overlap - cn * un;
    if (cn > 0) C.dampers.push_back({i, j, -cn * un * nrm});
    // tangential spring: carried over from the last step, rotated into the
    // current tangent plane, stretched by the tangential contact velocity
    const std::uint64_t key = pair_key(b_.id[i], b_.id[j]);
    Vec xi = Vec::Zero();
    if (auto it = C.tangential.find(key); it != C.tangential.end()) {
      const Vec& old = it->second.xi;
      xi = old - old.dot(nrm) * nrm;
      dissipated_ += 0.5 * kt * (old.squaredNorm() - xi.squaredNorm());
    }
    xi += ut * dt;
    Vec ft = -kt * xi;
    const double limit = cs.friction * std::max(fn, 0.0);  // no friction while the dashpot pulls
    if (ft.norm() > limit) {                               // sliding: the spring is cut back to the Coulomb limit
      const double stretched = xi.norm();
      ft *= ft.norm() > 0 ? limit / ft.norm() : 0.0;
      xi = -ft / kt;
      dissipated_ += limit * (stretched - xi.norm());  // the Coulomb force over the slip
    }
    next[key] = {xi, kt};
    C.elastic += 0.5 * kn * overlap * overlap + 0.5 * kt * xi.squaredNorm();
    apply(i, j, fn * nrm + ft, si, sj);
  }
  for (const auto& [key, t] : C.tangential)  // contacts that ended release their springs
    if (!next.count(key)) dissipated_ += 0.5 * t.kt * t.xi.squaredNorm();
  C.tangential.swap(next);
  // cohesive springs: broken beyond the maximum strain
  std::size_t k = 0;
  for (std::size_t s = 0; s < C.springs.size(); ++s) {
    const auto& sp = C.springs[s];
    if (sp.i >= n || sp.j >= n) continue;
    const Vec d = get(b_.x, sp.j) - get(b_.x, sp.i);
    const double L = d.norm(), strain = (L - sp.length0) / sp.length0;
    if (std::abs(strain) > cs.cohesion->max_strain || !(L > 0)) {
      ++C.broken;
      dissipated_ += sp.energy;
      continue;
    }
    const Vec nrm = d / L;
    const double un = (get(b_.v, sp.j) - get(b_.v, sp.i)).dot(nrm);
    const Vec Fj = -(sp.k * (L - sp.length0) + sp.c * un) * nrm;
    if (sp.c > 0) C.dampers.push_back({sp.i, sp.j, -sp.c * un * nrm});
    add(a_, sp.j, Fj / b_.m[sp.j]);
    add(a_, sp.i, -Fj / b_.m[sp.i]);
    C.springs[k] = sp;
    C.springs[k].energy = 0.5 * sp.k * (L - sp.length0) * (L - sp.length0);
    C.elastic += C.springs[k++].energy;
  }
  C.springs.resize(k);
}

// The contact duration of the stiffest, lightest pair, pi sqrt(mu / k_n),
// and of each cohesive spring, over 20; and a spring's stretch per step at
// most eta_c of its breaking stretch, so that it breaks near its maximum
// strain and the energy it held then is what the budget counts.
double System::contact_step_limit(const SoftSphere& m) const {
  const std::size_t n = b_.size();
  double dt = std::numeric_limits<double>::infinity();
  const double m_min = *std::min_element(b_.m.begin(), b_.m.end()), r_max = *std::max_element(b_.r.begin(), b_.r.end());
  dt = std::min(dt, M_PI * std::sqrt(0.5 * m_min / (m.youngs_modulus * 0.5 * r_max)) / 20);
  for (const auto& sp : contacts_->springs) {
    dt = std::min(dt, 2 * M_PI * std::sqrt(0.5 * m_min / sp.k) / 20);
    if (sp.i >= n || sp.j >= n) continue;
    const double un = std::abs((get(b_.v, sp.j) - get(b_.v, sp.i)).dot(get(b_.x, sp.j) - get(b_.x, sp.i))) /
                      std::max((get(b_.x, sp.j) - get(b_.x, sp.i)).norm(), 1e-300);
    if (un > 0) dt = std::min(dt, s_.eta_collision * m.cohesion->max_strain * sp.length0 / un);
  }
  return dt;
}

}  // namespace rubble::nbody
