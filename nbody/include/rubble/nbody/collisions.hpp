// SPDX-License-Identifier: GPL-3.0-or-later
// Collision models, one unit each under collisions/ (its parameters with
// their defaults, its configuration keys and its equations): merge, bounce,
// soft (soft-sphere contacts) and none, gathered in the Collisions variant;
// and the contact prediction the event-driven drift uses. Part of the
// N-body stage (rubble/nbody/nbody.hpp includes every part; docs/nbody.md).
#pragma once

#include <variant>
#include <vector>

#include "rubble/core/config.hpp"
#include "rubble/core/params.hpp"
#include "rubble/nbody/collisions/bounce.hpp"
#include "rubble/nbody/collisions/merge.hpp"
#include "rubble/nbody/collisions/soft_sphere.hpp"

namespace rubble::nbody {

/// Collision model "none": bodies pass through each other (gravity only).
struct NoCollisions {
  static constexpr const char* name = "none";
  static std::vector<KeyDoc> keys() { return {}; }
  static NoCollisions read(const config::Table&) { return {}; }
};

/// The model of a run: adding one is its unit, one alternative here and its
/// row in docs/nbody.md.
using Collisions = std::variant<Merge, Bounce, SoftSphere, NoCollisions>;

inline const char* collision_model_name(const Collisions& c) {
  return std::visit([](const auto& m) { return m.name; }, c);
}

/// A registered model and its keys, as `rubble nbody models` prints them.
struct CollisionModelInfo {
  const char* name;
  std::vector<KeyDoc> keys;
};
const std::vector<CollisionModelInfo>& collision_model_registry();

/// The [collisions] section: `model` (default merge) and that model's keys.
Collisions read_collisions(const config::Table& section);

/// The time (>= 0, relative to now) at which two spheres moving on straight
/// lines first touch, given their relative position d = x_j - x_i, relative
/// velocity u = v_j - v_i and contact distance R; negative if they do not
/// within `horizon`. Overlapping spheres that approach touch "now" (0); with
/// `overlap_counts`, overlapping ones count regardless of their motion.
double contact_time(const double d[3], const double u[3], double R, double horizon, bool overlap_counts);

}  // namespace rubble::nbody
