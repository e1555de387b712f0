// SPDX-License-Identifier: GPL-3.0-or-later
// The outcome of a two-body collision from its fragments, after the
// four-population model of Geretshauser et al. (2011) (docs/handoff.md
// "Collision outcome").
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "rubble/core/error.hpp"
#include "rubble/handoff/handoff.hpp"

namespace rubble::handoff {

namespace {
// The speed at which b moves away from a along the line joining them (> 0 apart).
double receding(const double xa[3], const double va[3], const double xb[3], const double vb[3]) {
  double r2 = 0, s = 0;
  for (int q = 0; q < 3; ++q) {
    const double dx = xb[q] - xa[q];
    r2 += dx * dx, s += dx * (vb[q] - va[q]);
  }
  return r2 > 0 ? s / std::sqrt(r2) : 0;
}
}  // namespace

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::stick:
      return "stick";
    case Outcome::bounce:
      return "bounce";
    case Outcome::fragment:
      return "fragment";
    case Outcome::mass_transfer:
      return "mass transfer";
    case Outcome::approaching:
      return "approaching";
  }
  return "?";
}

CollisionOutcome collision_outcome(const Particles& p, const std::vector<std::int64_t>& fragment,
                                   const std::vector<Fragment>& f, double tolerance) {
  if (!(tolerance > 0 && tolerance < 1))
    throw InputError("collision outcome: tolerance " + std::to_string(tolerance) +
                     " is outside (0, 1); give the share of a body's mass that may be lost, e.g. 0.1");
  const std::set<std::int32_t> bodies(p.body.begin(), p.body.end());
  if (bodies.size() != 2 || *bodies.begin() < 0)
    throw InputError("collision outcome: the state holds " + std::to_string(bodies.size()) +
                     " bodies with known ids; a collision outcome needs exactly two (target and projectile)");
  const std::int32_t a = *bodies.begin(), b = *bodies.rbegin();
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < p.size(); ++i) (p.body[i] == a ? ma : mb) += p.m[i];
  CollisionOutcome c;
  // The target is the more massive body (ties: the lower id).
  c.target_body = mb > ma ? b : a, c.projectile_body = mb > ma ? a : b;
  c.target_mass = std::max(ma, mb), c.projectile_mass = std::min(ma, mb);
  c.m1 = f.empty() ? 0 : f[0].mass;
  c.m2 = f.size() < 2 ? 0 : f[1].mass;
  for (std::size_t k = 2; k < f.size(); ++k) (f[k].members > 1 ? c.power_law : c.sub_resolution) += f[k].mass;
  // the bodies' centres too: a rebound still joined by a neck recedes as bodies, not as fragments
  double m1_target = 0, phi_m[2] = {0, 0}, m_phi[2] = {0, 0}, xb[2][3] = {}, vb[2][3] = {};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = fragment[i];
    if (k == 0 && p.body[i] == c.target_body) m1_target += p.m[i];
    if (k < 2 && !p.distention.empty()) phi_m[k] += p.m[i] / p.distention[i], m_phi[k] += p.m[i];
    const int j = p.body[i] == c.target_body ? 0 : 1;
    const double w = p.m[i] / (j == 0 ? c.target_mass : c.projectile_mass);
    for (int q = 0; q < 3; ++q) xb[j][q] += w * p.x[3 * i + q], vb[j][q] += w * p.v[3 * i + q];
  }
  c.m1_target_share = c.m1 > 0 ? m1_target / c.m1 : 0;
  for (int k = 0; k < 2; ++k) (k == 0 ? c.phi1 : c.phi2) = m_phi[k] > 0 ? phi_m[k] / m_phi[k] : 0;
  if (f.size() >= 2) c.separation_speed = receding(f[0].x, f[0].v, f[1].x, f[1].v);
  c.bodies_separation_speed = receding(xb[0], vb[0], xb[1], vb[1]);
  const double mt = c.target_mass, mp = c.projectile_mass, d = tolerance;
  if (c.m1 >= mt + (1 - d) * mp) c.outcome = Outcome::stick;
  else if (c.m1 < (1 - d) * mt) c.outcome = Outcome::fragment;
  else if (c.m2 >= (1 - d) * mp) c.outcome = c.separation_speed >= 0 ? Outcome::bounce : Outcome::approaching;
  else c.outcome = Outcome::mass_transfer;
  return c;
}

}  // namespace rubble::handoff
