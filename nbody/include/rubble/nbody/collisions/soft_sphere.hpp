// SPDX-License-Identifier: GPL-3.0-or-later
// Collision model "soft": soft-sphere contact forces (Cundall & Strack 1979,
// as in pkdgrav's soft-sphere code, Schwartz, Richardson & Michel 2012):
// a normal linear spring k_n = E r_i r_j / (r_i + r_j) with a dashpot whose
// damping gives the coefficient of restitution eps_n,
//   gamma = 2 zeta sqrt(mu k_n),  zeta = -ln eps / sqrt(pi^2 + ln^2 eps),
// a tangential spring k_t on the accumulated tangential displacement, cut
// back to the Coulomb limit mu_f F_n when sliding; and optional cohesive
// springs between the bodies touching at the start (the spring model of
// Michel 2011): stiffness E pi min(r)^2 / L0, a fraction of critical
// damping, broken beyond the maximum strain. The forces, the springs and
// the step limit are in nbody/src/collisions/soft_sphere.cpp.
#pragma once

#include <optional>
#include <vector>

#include "rubble/core/config.hpp"
#include "rubble/core/params.hpp"

namespace rubble::nbody {

/// Cohesive springs (`cohesion = true` and the cohesion_* keys).
struct CohesiveSprings {
  double youngs_modulus = 0.0;  ///< spring stiffness k = E pi r_ij^2 / L0 for r_ij = min(r_i, r_j) [Pa]
  double max_strain = 0.01;     ///< a spring breaks beyond |L - L0| / L0
  double damping = 0.1;         ///< fraction of critical damping of each spring
  double range = 1.05;          ///< bodies closer than this x (r_i + r_j) get a spring
};

inline constexpr Param<CohesiveSprings> cohesive_spring_params[] = {
    {"cohesion_youngs_modulus", "Pa", &CohesiveSprings::youngs_modulus, nullptr, Need::required},
    {"cohesion_max_strain", "1", &CohesiveSprings::max_strain},
    {"cohesion_damping", "1", &CohesiveSprings::damping},
    {"cohesion_range", "1", &CohesiveSprings::range},
};

struct SoftSphere {
  static constexpr const char* name = "soft";
  double youngs_modulus = 0.0;              ///< sets the normal spring k_n = E r_i r_j / (r_i + r_j) [Pa]
  double restitution_normal = 0.5;          ///< eps_n of the dashpot
  double friction = 0.5;                    ///< Coulomb coefficient mu_f of the tangential spring
  double tangential_stiffness = 2.0 / 7.0;  ///< k_t / k_n
  std::optional<CohesiveSprings> cohesion;  ///< none: no cohesive springs
  static std::vector<KeyDoc> keys();
  /// [collisions] of model "soft"; errors name the key.
  static SoftSphere read(const config::Table& t);
};

inline constexpr Param<SoftSphere> soft_sphere_params[] = {
    {"youngs_modulus", "Pa", &SoftSphere::youngs_modulus, nullptr, Need::required},
    {"restitution_normal", "1", &SoftSphere::restitution_normal},
    {"friction", "1", &SoftSphere::friction},
    {"tangential_stiffness", "1", &SoftSphere::tangential_stiffness},
};

/// Damping coefficient of a linear spring-dashpot of stiffness k and reduced
/// mass mu with coefficient of restitution e (the gamma above).
double dashpot_damping(double e, double mu, double k);

}  // namespace rubble::nbody
