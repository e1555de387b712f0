// SPDX-License-Identifier: GPL-3.0-or-later
// Strength model "collins": the pressure- and damage-dependent yield stress
// of Collins, Melosh & Ivanov (2004) as miluphcuda writes it (Rutz n.d.
// eqs 17-19):
//   intact   Y_I = Y0 + mu_i p / (1 + mu_i p / (Y_M - Y0))   (p >= 0; Lundborg's curve)
//   damaged  Y_D = min(mu_d p, Y_I)                          (Drucker-Prager, zero in tension)
//   Y = (1 - D) Y_I + D Y_D,  mu_i = tan(friction angle intact), mu_d = tan(friction angle damaged)
#pragma once

#include <span>
#include <vector>

#include "rubble/hydro/models/input.hpp"
#include "rubble/core/params.hpp"

namespace rubble::hydro {

struct Collins {
  static constexpr const char* name = "collins";
  static constexpr const char* fields = "DeviatoricStress";
  static constexpr FieldSet evolves{Field::stress};  ///< the state fields it evolves
  static constexpr const char* effect =
      "strength (Hooke/Jaumann, Collins pressure-dependent yield)";  ///< for the run log
  double cohesion = 0.0;                                             ///< Y0, the shear strength at p = 0 [Pa]
  double friction_angle_intact = 0.0;                                ///< [rad]
  double friction_angle_damaged = 0.0;                               ///< [rad]
  double yield_max = 0.0;             ///< Y_M, the shear strength at infinite pressure [Pa]
  double friction_intact = 0.0;       ///< mu_i = tan(friction_angle_intact), set by finish_collins
  double friction_damaged = 0.0;      ///< mu_d = tan(friction_angle_damaged)
  static std::vector<KeyDoc> keys();  ///< its scene keys, with the material's moduli it reads
  static Collins read(const ModelInput& in);
  void record(const SolidModel& s, std::vector<SolidParameter>& out) const;  ///< for /Materials
  double yield(double p, double D, double rho, const SolidModel& s) const;
};

inline constexpr Param<Collins> collins_params[] = {
    {"cohesion", "Pa", &Collins::cohesion, nullptr, Need::required},
    {"friction_angle_intact", "rad", &Collins::friction_angle_intact, nullptr, Need::required},
    {"friction_angle_damaged", "rad", &Collins::friction_angle_damaged, nullptr, Need::required},
    {"yield_max", "Pa", &Collins::yield_max, nullptr, Need::required},
};

/// The friction coefficients of the angles (for parameter sets built in code).
Collins finish_collins(Collins c);

/// Y(p, D) (>= 0). Below p = 0 the intact curve falls linearly with its slope
/// at 0 and stops at zero (no strength under a tension above Y0 / mu_i).
double yield_stress(const Collins& m, double pressure, double damage);

}  // namespace rubble::hydro
