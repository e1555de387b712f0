// SPDX-License-Identifier: GPL-3.0-or-later
// Equations of state p(rho, u) with sound speed, each a small struct with the
// same interface (evaluate), gathered in the EquationOfState variant.
//
//   ideal gas        p = (gamma - 1) rho u
//   stiffened gas    p = (gamma - 1) rho u - gamma p_inf       (Harlow & Amsden 1971)
//   Murnaghan        p = K0/n [(rho/rho0)^n - 1]                (Murnaghan 1944)
//   Tillotson        Rutz n.d. eqs 20-21 (Tillotson 1962; Melosh 1989 App. II):
//                    compressed/cold branch for rho >= rho0 or u <= E_iv,
//                    expanded branch for rho < rho0 and u >= E_cv, and linear
//                    interpolation in u between them for E_iv < u < E_cv;
//                    optionally p = 0 for u < E_cv below rho_limit rho0
//                    (fragmented rock carries no tension; miluphcuda, Rutz n.d.).
//
// The sound speed is c^2 = (dp/drho)_u + p/rho^2 (dp/du)_rho, with the
// derivatives in closed form for every branch, and a floor c >= c_min.
#pragma once

#include <string>
#include <string_view>
#include <variant>

namespace rubble::hydro {

/// Which branch of an EOS gave the state (for Tillotson; other EOS have one).
enum class EosRegime { single, compressed, cold_expanded, hybrid, hot_expanded, below_rho_limit };
std::string_view regime_name(EosRegime r);

struct EosState {
  double pressure = 0.0;     ///< Pa (negative: tension)
  double sound_speed = 0.0;  ///< m/s, >= the EOS floor
  EosRegime regime = EosRegime::single;
  double dp_drho = 0.0;  ///< (dp/drho) at constant u [m^2/s^2]
  double dp_du = 0.0;    ///< (dp/du) at constant rho [kg/m^3]
};

struct IdealGas {
  double gamma = 1.4;
  double sound_speed_min = 0.0;
  EosState evaluate(double rho, double u) const;
};

struct StiffenedGas {
  double gamma = 4.4;
  double p_inf = 6e8;  ///< Pa
  double sound_speed_min = 0.0;
  EosState evaluate(double rho, double u) const;
};

struct Murnaghan {
  double rho0 = 0.0;  ///< kg/m^3
  double K0 = 0.0;    ///< bulk modulus at rho0 [Pa]
  double n = 4.0;     ///< dK/dp
  double sound_speed_min = 0.0;
  EosState evaluate(double rho, double u) const;
};

struct Tillotson {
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

using EquationOfState = std::variant<IdealGas, StiffenedGas, Murnaghan, Tillotson>;

inline EosState evaluate(const EquationOfState& eos, double rho, double u) {
  return std::visit([&](const auto& e) { return e.evaluate(rho, u); }, eos);
}

/// The specific internal energy u >= 0 at which the EOS gives pressure p at
/// density rho (bisection in u; p must rise with u, as it does for the ideal
/// and stiffened gas and Tillotson). Throws std::invalid_argument, saying
/// why, when no such u exists (the pressure at u = 0 already exceeds p, or
/// the pressure does not depend on u, as for Murnaghan).
double energy_at_pressure(const EquationOfState& eos, double rho, double p);

/// The state of a porous material of bulk density rho and distention alpha:
/// the matrix EOS at alpha rho, its pressure divided by alpha (Jutzi, Benz &
/// Michel 2008; Rutz n.d. eq. 23). alpha = 1 is the EOS itself.
inline EosState evaluate_porous(const EquationOfState& eos, double rho, double u, double alpha) {
  if (alpha == 1.0) return evaluate(eos, rho, u);
  EosState s = evaluate(eos, alpha * rho, u);
  s.pressure /= alpha;
  return s;
}

/// "ideal_gas", "stiffened_gas", "murnaghan", "tillotson".
std::string_view eos_name(const EquationOfState& eos);

}  // namespace rubble::hydro
