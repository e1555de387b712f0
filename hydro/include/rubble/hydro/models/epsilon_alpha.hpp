// SPDX-License-Identifier: GPL-3.0-or-later
// Porosity model "epsilon_alpha" (Wuennemann, Collins & Melosh 2006;
// elastic branch of Collins, Melosh & Wuennemann 2011): the distention is a
// function of the volumetric strain eps_v = -ln(rho / rho_init):
//   alpha0                                   for eps_v >= eps_e
//   alpha0 exp(kappa (eps_v - eps_e))        down to alpha_x (at eps_x)
//   1 + (alpha_x - 1) ((eps_c - eps_v) / (eps_c - eps_x))^2   to eps_c,
//   eps_c = eps_x + 2 (1 - alpha_x) / (kappa alpha_x)         (slopes continuous)
// With c_e given, eps_v > eps_e is a reversible elastic branch
// d alpha/d eps_v = alpha (1 - chi^2), chi = c(alpha)/c_0 linear in alpha
// from 1 at alpha = 1 to c_e/c_0 at alpha0. p = p_s(alpha rho, u) / alpha.
// Evolved: alpha ("Distention") and eps_v.
#pragma once

#include <span>
#include <vector>

#include "rubble/hydro/eos.hpp"
#include "rubble/hydro/models/input.hpp"
#include "rubble/core/params.hpp"

namespace rubble::hydro {

struct EpsilonAlpha {
  static constexpr const char* name = "epsilon_alpha";
  static constexpr const char* fields = "Distention";
  static constexpr FieldSet evolves{Field::distention, Field::volumetric_strain};  ///< the state fields it evolves
  static constexpr const char* effect = "porosity (epsilon-alpha)";                ///< for the run log
  double alpha0 = 1.0;                                                             ///< initial distention
  double eps_e = 0.0;                 ///< elastic volumetric strain limit (<= 0)
  double kappa = 0.0;                 ///< exponential compaction rate (0 < kappa <= 1)
  double alpha_x = 0.0;               ///< distention where the power law takes over (1 < alpha_x <= alpha0)
  double c_e = 0.0;                   ///< sound speed of the porous material at alpha0 [m/s] (0: no elastic branch)
  double c_0 = 0.0;                   ///< matrix sound speed at rest [m/s] (0: from the EOS)
  bool compaction_damage = false;     ///< compaction adds damage D_p = 1 - (alpha - 1)/(alpha0 - 1)
  static std::vector<KeyDoc> keys();  ///< its scene keys, with the material's moduli it reads
  static EpsilonAlpha read(const ModelInput& in);
  void record(const SolidModel& s, std::vector<SolidParameter>& out) const;  ///< for /Materials
};

inline constexpr Param<EpsilonAlpha> epsilon_alpha_params[] = {
    {"eps_e", "1", &EpsilonAlpha::eps_e, nullptr, Need::required},
    {"kappa", "1", &EpsilonAlpha::kappa, nullptr, Need::required},
    {"alpha_x", "1", &EpsilonAlpha::alpha_x, nullptr, Need::required},
    {"c_e", "m/s", &EpsilonAlpha::c_e},
    {"c_0", "m/s", &EpsilonAlpha::c_0, nullptr, Need::derived, "the EOS at rest"},
    {"compaction_damage", "bool", nullptr, &EpsilonAlpha::compaction_damage},
};

/// alpha(eps_v) and its slope d alpha/d eps_v.
double epsilon_alpha_curve(const EpsilonAlpha& m, double eps_v);
double epsilon_alpha_slope(const EpsilonAlpha& m, double eps_v);
/// d alpha/d eps_v of the reversible elastic branch (eps_v > eps_e): alpha
/// (1 - chi^2), which makes the porous bulk modulus chi^2 K / alpha. 0 without c_e.
double epsilon_alpha_elastic_slope(const EpsilonAlpha& m, double alpha);

/// d alpha/dt for d eps_v/dt = de: along the elastic branch above eps_e
/// (both ways), along the curve under compaction on it, 0 otherwise.
inline double epsilon_alpha_rate(const EpsilonAlpha& m, double eps_v, double alpha, double de) {
  if (eps_v > m.eps_e) return epsilon_alpha_elastic_slope(m, alpha) * de;
  if (de < 0.0 && alpha >= epsilon_alpha_curve(m, eps_v) * (1.0 - 1e-12)) return epsilon_alpha_slope(m, eps_v) * de;
  return 0.0;
}

/// dp/drho with alpha moving along alpha(eps_v) on the curve (or its elastic
/// branch), frozen off it; `state` is the EOS at alpha rho with p / alpha.
double epsilon_alpha_sound_speed_squared(const EpsilonAlpha& m, double alpha, double rho, double eps_v,
                                         const EosState& state);

}  // namespace rubble::hydro
