// SPDX-License-Identifier: GPL-3.0-or-later
// Collision model "bounce": hard spheres with normal and tangential
// restitution (Richardson 1994, as in pkdgrav). The impulse at the contact
// point
//   J = mu (1 + eps_n) u_n + (1 - eps_t) u_t / (1/mu + a_i^2/I_i + a_j^2/I_j)
// reverses the normal contact velocity times eps_n and scales the tangential
// one by eps_t; spins change by the impulse's torque (I = 2/5 m r^2). The
// arms a_i, a_j reach one common point on the line of centres, so angular
// momentum is conserved exactly even for overlapping bodies. With
// merge_speed_factor = f > 0, pairs meeting slower than f times their mutual
// escape speed merge instead.
#pragma once

#include <cstddef>
#include <vector>

#include "rubble/core/config.hpp"
#include "rubble/core/params.hpp"
#include "rubble/nbody/bodies.hpp"

namespace rubble::nbody {

struct Bounce {
  static constexpr const char* name = "bounce";
  double restitution_normal = 0.5;      ///< eps_n
  double restitution_tangential = 1.0;  ///< eps_t: 1 smooth spheres, 0 the contact point sticks
  double merge_speed_factor = 0.0;      ///< merge when |v_rel| < f v_esc of the pair (0: never)
  static std::vector<KeyDoc> keys();
  /// [collisions] of model "bounce"; errors name the key.
  static Bounce read(const config::Table& t);
};

inline constexpr Param<Bounce> bounce_params[] = {
    {"restitution_normal", "1", &Bounce::restitution_normal},
    {"restitution_tangential", "1", &Bounce::restitution_tangential},
    {"merge_speed_factor", "1", &Bounce::merge_speed_factor},
};

/// The hard-sphere bounce above between bodies i and j. Momentum and angular
/// momentum are conserved exactly. Returns the kinetic energy lost [J].
double bounce(Bodies& b, std::size_t i, std::size_t j, double eps_n, double eps_t);

}  // namespace rubble::nbody
