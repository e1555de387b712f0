// SPDX-License-Identifier: GPL-3.0-or-later
// Porosity model "p_alpha" (Jutzi, Benz & Michel 2008; Rutz n.d. eqs 23-27):
//   p = p_s(alpha rho, u) / alpha                                  (eq. 23)
//   crush curve alpha_c(p) = 1 + (alpha_e - 1) (p_s - p)^2 / (p_s - p_e)^2
//                 between p_e and p_s, alpha_e below, 1 above       (eq. 24)
//   elastic branch d alpha/dp = alpha^2/K (1 - 1/h^2),
//                 h = 1 + (alpha - 1)(c_e - c_0) / (c_0 (alpha_e - 1))   (eqs 26-27)
//   d alpha/dt    the chain-rule form of Michel 2011 on either branch
//   optional compaction damage D_p = 1 - (alpha - 1)/(alpha0 - 1) (Michel 2011).
// Evolved: alpha ("Distention").
#pragma once

#include <span>
#include <vector>
#include <utility>

#include "rubble/hydro/eos.hpp"
#include "rubble/hydro/models/input.hpp"
#include "rubble/core/params.hpp"

namespace rubble::hydro {

struct PAlpha {
  static constexpr const char* name = "p_alpha";
  static constexpr const char* fields = "Distention";
  static constexpr FieldSet evolves{Field::distention};        ///< the state fields it evolves
  static constexpr const char* effect = "porosity (P-alpha)";  ///< for the run log
  double alpha0 = 1.0;             ///< initial distention (the scene gives it, or `porosity`)
  double alpha_e = 0.0;            ///< distention at p_e (0: alpha0)
  double p_e = 0.0;                ///< elastic limit pressure [Pa]
  double p_s = 0.0;                ///< pressure of full compaction [Pa]
  double c_e = 0.0;                ///< sound speed of the porous material at p_e [m/s]
  double c_0 = 0.0;                ///< sound speed of the matrix at rest [m/s] (0: from the EOS at rho0)
  bool compaction_damage = false;  ///< compaction adds damage D_p
  double alpha_elastic() const { return alpha_e > 0.0 ? alpha_e : alpha0; }
  static std::vector<KeyDoc> keys();  ///< its scene keys, with the material's moduli it reads
  static PAlpha read(const ModelInput& in);
  void record(const SolidModel& s, std::vector<SolidParameter>& out) const;  ///< for /Materials
};

inline constexpr Param<PAlpha> p_alpha_params[] = {
    {"alpha_e", "1", &PAlpha::alpha_e, nullptr, Need::derived, "alpha0"},
    {"p_e", "Pa", &PAlpha::p_e, nullptr, Need::required},
    {"p_s", "Pa", &PAlpha::p_s, nullptr, Need::required},
    {"c_e", "m/s", &PAlpha::c_e, nullptr, Need::required},
    {"c_0", "m/s", &PAlpha::c_0, nullptr, Need::derived, "the EOS at rest"},
    {"compaction_damage", "bool", nullptr, &PAlpha::compaction_damage},
};

/// The crush curve alpha_c(p) and its slope d alpha/dp (nonzero for p_e < p < p_s).
double crush_curve(const PAlpha& m, double pressure);
double crush_slope(const PAlpha& m, double pressure);
/// d alpha/dp of the reversible elastic branch at alpha (eqs 26-27), with K the matrix bulk modulus.
double elastic_slope(const PAlpha& m, double bulk_modulus, double alpha);
/// The pressure rise along the elastic branch from distention `from` down
/// to `to` <= from: the integral of dp/d alpha = 1/elastic_slope in closed
/// form (partial fractions in alpha - 1). +inf where the branch cannot reach
/// `to` (to <= 1, or no elastic compaction: c_e >= c_0 or alpha_e = 1).
double elastic_pressure_rise(const PAlpha& m, double bulk_modulus, double from, double to);
/// Whether a state (alpha, p) is on the crush curve (loading there compacts along it).
bool on_crush_curve(const PAlpha& m, double alpha, double pressure);

/// d alpha/dt at a material point of bulk density rho, energy u and
/// distention alpha whose density and energy change at drho_dt, du_dt (the
/// chain-rule form of Michel 2011). A state on the crush curve that is loaded
/// compacts along it (or faster, where the elastic branch is steeper); every
/// other state moves on the reversible elastic branch.
double distention_rate(const PAlpha& m, double bulk_modulus, const EquationOfState& eos, double alpha, double rho,
                       double u, double drho_dt, double du_dt);

/// sqrt(dp/drho) with alpha moving along the branch the state is on (the
/// viscosity's sound speed); `state` is the EOS at alpha rho with p / alpha.
/// Negative where the branch gives no real speed (the caller keeps the frozen one).
double p_alpha_sound_speed_squared(const PAlpha& m, double bulk_modulus, double alpha, double rho,
                                   const EosState& state);

/// The projection after a step (Sph::project): alpha of a loaded step raised
/// to the return map along the elastic branch from the step's start
/// (`start`, null for a projection without one), then kept at or below the crush curve at its own
/// pressure; returns the new alpha (in [1, top], top = alpha0).
struct PorousPoint {
  double rho, u, alpha;
};
double p_alpha_project(const PAlpha& m, double bulk_modulus, const EquationOfState& eos, double rho, double u,
                       double alpha, const PorousPoint* start);

}  // namespace rubble::hydro
