// SPDX-License-Identifier: GPL-3.0-or-later
// Collision model "bounce" (collisions/bounce.hpp): its keys and the impulse.
#include "rubble/nbody/collisions/bounce.hpp"

#include "../detail.hpp"

namespace rubble::nbody {

using detail::get;
using detail::kinetic;
using detail::put;

std::vector<KeyDoc> Bounce::keys() { return describe<Bounce>(bounce_params); }

Bounce Bounce::read(const config::Table& t) {
  Bounce m = read_params<Bounce>(t, bounce_params, nullptr);
  if (!(m.restitution_normal >= 0 && m.restitution_normal <= 1)) t.fail("restitution_normal", "must be in [0, 1]");
  if (!(m.restitution_tangential >= -1 && m.restitution_tangential <= 1))
    t.fail("restitution_tangential", "must be in [-1, 1]");
  if (!(m.merge_speed_factor >= 0)) t.fail("merge_speed_factor", "must not be negative (0: never merge)");
  return m;
}

double bounce(Bodies& b, std::size_t i, std::size_t j, double eps_n, double eps_t) {
  const Vec xi = get(b.x, i), xj = get(b.x, j);
  const Vec d = xj - xi;
  const double dist = d.norm();
  if (!(dist > 0)) return 0.0;  // coincident centres: no normal, nothing to do
  const Vec n = d / dist;
  // arms to one common contact point on the line of centres (at contact they
  // are the radii), so that angular momentum is conserved even for overlaps
  const double ai = dist * b.r[i] / (b.r[i] + b.r[j]), aj = dist - ai;
  const Vec si = ai * n, sj = -aj * n;
  Vec vi = get(b.v, i), vj = get(b.v, j), wi = get(b.w, i), wj = get(b.w, j);
  const Vec u = (vj + wj.cross(sj)) - (vi + wi.cross(si));
  const double un = u.dot(n);
  if (un >= 0) return 0.0;  // separating
  const double e0 = kinetic(b, i) + kinetic(b, j);
  const Vec ut = u - un * n;
  const double mi = b.m[i], mj = b.m[j], mu = mi * mj / (mi + mj);
  const double Ii = inertia_factor * mi * b.r[i] * b.r[i], Ij = inertia_factor * mj * b.r[j] * b.r[j];
  const Vec J = mu * (1 + eps_n) * un * n + (1 - eps_t) * ut / (1 / mu + ai * ai / Ii + aj * aj / Ij);
  vi += J / mi;
  vj -= J / mj;
  wi += si.cross(J) / Ii;
  wj += sj.cross(-J) / Ij;
  put(b.v, i, vi);
  put(b.v, j, vj);
  put(b.w, i, wi);
  put(b.w, j, wj);
  return e0 - kinetic(b, i) - kinetic(b, j);
}

}  // namespace rubble::nbody
