// SPDX-License-Identifier: GPL-3.0-or-later
// EOS "tillotson" (Tillotson 1962; Melosh 1989 App. II; Rutz n.d. eqs
// 20-21): the compressed/cold branch for rho >= rho0 or u <= E_iv, the
// expanded branch for rho < rho0 and u >= E_cv, and linear interpolation in
// u between them for E_iv < u < E_cv; optionally p = 0 for u < E_cv below
// rho_limit rho0 (fragmented rock carries no tension; miluphcuda, Rutz n.d.
// section 3.2.2). The derivatives are in closed form on every branch.
#pragma once

#include <span>

#include "rubble/hydro/eos/state.hpp"
#include "rubble/core/params.hpp"

namespace rubble::hydro {

struct Tillotson {
  static constexpr const char* name = "tillotson";
  double rho0 = 0.0;  ///< reference density [kg/m^3]
  double A = 0.0;     ///< [Pa]
  double B = 0.0;     ///< [Pa]
  double E0 = 0.0;    ///< [J/kg]
  double E_iv = 0.0;  ///< energy of incipient vaporisation [J/kg]
  double E_cv = 0.0;  ///< energy of complete vaporisation [J/kg]
  double a = 0.5, b = 1.5, alpha = 5.0, beta = 5.0;
  double sound_speed_min = 0.0;  ///< floor [m/s]
  /// Material below complete vaporisation (u < E_cv) expanded below rho_limit rho0 carries no
  /// pressure (miluphcuda's rho_limit, 0.95 in Rutz n.d. section 3.2.2; 0: off).
  double rho_limit = 0.0;
  EosState evaluate(double rho, double u) const;
  /// The compressed/cold formula (eq. 20), its derivatives included.
  EosState compressed(double rho, double u) const;
  /// The expanded formula (eq. 21), its derivatives included.
  EosState expanded(double rho, double u) const;
};

inline constexpr Param<Tillotson> tillotson_params[] = {
    {"rho0", "kg/m^3", &Tillotson::rho0, nullptr, Need::required},
    {"A", "Pa", &Tillotson::A, nullptr, Need::required},
    {"B", "Pa", &Tillotson::B, nullptr, Need::required},
    {"E0", "J/kg", &Tillotson::E0, nullptr, Need::required},
    {"E_iv", "J/kg", &Tillotson::E_iv, nullptr, Need::required},
    {"E_cv", "J/kg", &Tillotson::E_cv, nullptr, Need::required},
    {"a", "1", &Tillotson::a, nullptr, Need::required},
    {"b", "1", &Tillotson::b, nullptr, Need::required},
    {"alpha", "1", &Tillotson::alpha, nullptr, Need::required},
    {"beta", "1", &Tillotson::beta, nullptr, Need::required},
    {"sound_speed_min", "m/s", &Tillotson::sound_speed_min},
    {"rho_limit", "1", &Tillotson::rho_limit},
};
/// The parameter list of the model (for the generic readers of eos.hpp).
inline std::span<const Param<Tillotson>> params_of(const Tillotson&) { return tillotson_params; }

}  // namespace rubble::hydro
