// SPDX-License-Identifier: GPL-3.0-or-later
// What every equation of state returns: p(rho, u), the sound speed and the
// derivatives, with the branch that gave them.
#pragma once

#include <string_view>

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

/// c = sqrt((dp/drho)_u + p/rho^2 (dp/du)_rho), at least `floor`.
double eos_sound_speed(double rho, double p, double dp_drho, double dp_du, double floor);

}  // namespace rubble::hydro
