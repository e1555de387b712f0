// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/eos.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rubble::hydro {

std::string_view regime_name(EosRegime r) {
  switch (r) {
    case EosRegime::single:
      return "single";
    case EosRegime::compressed:
      return "compressed";
    case EosRegime::cold_expanded:
      return "cold expanded";
    case EosRegime::hybrid:
      return "hybrid (interpolated)";
    case EosRegime::hot_expanded:
      return "hot expanded";
    case EosRegime::below_rho_limit:
      return "below rho_limit (no pressure)";
  }
  return "?";
}

std::string_view eos_name(const EquationOfState& eos) {
  return std::visit([](const auto& e) -> std::string_view { return e.name; }, eos);
}

double eos_sound_speed(double rho, double p, double dp_drho, double dp_du, double floor) {
  double c2 = dp_drho + p / (rho * rho) * dp_du;
  return std::max(c2 > 0.0 ? std::sqrt(c2) : 0.0, floor);
}

double energy_at_pressure(const EquationOfState& eos, double rho, double p) {
  auto pressure = [&](double u) { return evaluate(eos, rho, u).pressure; };
  double lo = 0.0, hi = 1.0;
  if (pressure(lo) > p)
    throw std::invalid_argument("the pressure at this density is " + std::to_string(pressure(lo)) +
                                " Pa with no internal energy, above the " + std::to_string(p) + " Pa asked for");
  for (int k = 0; pressure(hi) < p; ++k) {
    if (k > 1100 || !std::isfinite(hi))
      throw std::invalid_argument("the equation of state's pressure does not reach " + std::to_string(p) +
                                  " Pa by raising the internal energy (it does not depend on it)");
    lo = hi;
    hi *= 2.0;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (pressure(mid) < p ? lo : hi) = mid;
  }
  const double u = 0.5 * (lo + hi), reached = pressure(u);
  // A pressure that jumps in u (Tillotson below rho_limit rho0 holds none
  // until u = E_cv) has no u that gives p: the bisection ends at the jump.
  if (!(std::fabs(reached - p) <= 1e-9 * std::fabs(p) + 1e-300))
    throw std::invalid_argument("no internal energy gives " + std::to_string(p) + " Pa at this density (the pressure " +
                                "jumps past it, to " + std::to_string(reached) + " Pa)");
  return u;
}

double density_at_pressure(const EquationOfState& eos, double u, double p, double guess) {
  auto pressure = [&](double rho) { return evaluate(eos, rho, u).pressure; };
  double lo = guess, hi = guess;
  for (int k = 0; pressure(lo) > p; ++k) {
    if (k > 400) throw std::invalid_argument("no density below the guess gives " + std::to_string(p) + " Pa");
    lo /= 1.05;
  }
  for (int k = 0; pressure(hi) < p; ++k) {
    if (k > 400) throw std::invalid_argument("no density above the guess gives " + std::to_string(p) + " Pa");
    hi *= 1.05;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (pressure(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace rubble::hydro
