// SPDX-License-Identifier: GPL-3.0-or-later
// Collision model "merge": perfect merging of two spheres that touch while
// approaching. Mass, momentum and angular momentum (orbital about the new
// centre of mass plus both spins) are conserved exactly; the radius
// conserves volume; damage is mass-weighted. No parameters.
#pragma once

#include <cstddef>
#include <vector>

#include "rubble/core/config.hpp"
#include "rubble/core/params.hpp"
#include "rubble/nbody/bodies.hpp"

namespace rubble::nbody {

struct Merge {
  static constexpr const char* name = "merge";
  static std::vector<KeyDoc> keys() { return {}; }
  static Merge read(const config::Table&) { return {}; }
};

/// Perfect merging of body j into body i (i keeps the heavier body's id):
/// mass, momentum and angular momentum (orbital about the new centre of mass
/// plus spins) are conserved exactly; the radius conserves volume. Returns
/// the kinetic energy lost [J].
double merge(Bodies& b, std::size_t i, std::size_t j);

}  // namespace rubble::nbody
