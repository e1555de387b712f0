// SPDX-License-Identifier: GPL-3.0-or-later
// Collision model "merge" (collisions/merge.hpp).
#include "rubble/nbody/collisions/merge.hpp"

#include <cmath>

#include "../detail.hpp"

namespace rubble::nbody {

using detail::get;
using detail::kinetic;
using detail::put;

double merge(Bodies& b, std::size_t i, std::size_t j) {
  const double e0 = kinetic(b, i) + kinetic(b, j);
  const double mi = b.m[i], mj = b.m[j], M = mi + mj;
  const Vec xi = get(b.x, i), xj = get(b.x, j), vi = get(b.v, i), vj = get(b.v, j);
  const Vec X = (mi * xi + mj * xj) / M, V = (mi * vi + mj * vj) / M;
  const Vec L = inertia_factor * mi * b.r[i] * b.r[i] * get(b.w, i) +
                inertia_factor * mj * b.r[j] * b.r[j] * get(b.w, j) + mi * (xi - X).cross(vi - V) +
                mj * (xj - X).cross(vj - V);
  const double r = std::cbrt(b.r[i] * b.r[i] * b.r[i] + b.r[j] * b.r[j] * b.r[j]);
  put(b.x, i, X);
  put(b.v, i, V);
  put(b.w, i, L / (inertia_factor * M * r * r));
  b.damage[i] = (mi * b.damage[i] + mj * b.damage[j]) / M;
  if (mj > mi || (mj == mi && b.id[j] < b.id[i])) b.id[i] = b.id[j];
  b.m[i] = M;
  b.r[i] = r;
  return e0 - kinetic(b, i);
}

}  // namespace rubble::nbody
