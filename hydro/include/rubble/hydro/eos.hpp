// SPDX-License-Identifier: GPL-3.0-or-later
// Equations of state p(rho, u) with sound speed: one unit per model under
// eos/ (its struct, parameters with their defaults, scene keys and
// equations), gathered in the EquationOfState variant:
//
//   ideal_gas        p = (gamma - 1) rho u
//   stiffened_gas    p = (gamma - 1) rho u - gamma p_inf       (Harlow & Amsden 1971)
//   murnaghan        p = K0/n [(rho/rho0)^n - 1]                (Murnaghan 1944)
//   tillotson        Rutz n.d. eqs 20-21 (Tillotson 1962; Melosh 1989 App. II)
//
// The sound speed is c^2 = (dp/drho)_u + p/rho^2 (dp/du)_rho, with the
// derivatives in closed form for every branch, and a floor c >= c_min.
#pragma once

#include <string>
#include <string_view>
#include <variant>

#include "rubble/hydro/eos/ideal_gas.hpp"
#include "rubble/hydro/eos/murnaghan.hpp"
#include "rubble/hydro/eos/state.hpp"
#include "rubble/hydro/eos/stiffened_gas.hpp"
#include "rubble/hydro/eos/tillotson.hpp"

namespace rubble::hydro {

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

/// The density at which the EOS gives pressure p at specific energy u, found
/// by bracketing outward from `guess` and bisection (p must rise with the
/// density there, as it does near the reference density of every model).
/// Throws std::invalid_argument when no bracket is found.
double density_at_pressure(const EquationOfState& eos, double u, double p, double guess);

/// The state of a porous material of bulk density rho and distention alpha:
/// the matrix EOS at alpha rho, its pressure divided by alpha (Jutzi, Benz &
/// Michel 2008; Rutz n.d. eq. 23). alpha = 1 is the EOS itself.
inline EosState evaluate_porous(const EquationOfState& eos, double rho, double u, double alpha) {
  if (alpha == 1.0) return evaluate(eos, rho, u);
  EosState s = evaluate(eos, alpha * rho, u);
  s.pressure /= alpha;
  return s;
}

/// Whether material at (matrix) density rho and energy u can carry no shear
/// stress: Tillotson material that has come apart (below rho_limit rho0 with
/// u < E_cv, where it carries no pressure either) or is vapour (expanded with
/// u >= E_cv). The other models describe intact matter: never.
inline bool shear_free(const EquationOfState& eos, double rho, double u) {
  const Tillotson* t = std::get_if<Tillotson>(&eos);
  if (!t || rho >= t->rho0) return false;
  return u >= t->E_cv || rho < t->rho_limit * t->rho0;
}

/// The model's name as scenes write it ("ideal_gas", ..., "tillotson").
std::string_view eos_name(const EquationOfState& eos);

}  // namespace rubble::hydro
