// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/eos/ideal_gas.hpp"

namespace rubble::hydro {

EosState IdealGas::evaluate(double rho, double u) const {
  EosState s;
  s.pressure = (gamma - 1.0) * rho * u;
  s.dp_drho = (gamma - 1.0) * u;
  s.dp_du = (gamma - 1.0) * rho;
  s.sound_speed = eos_sound_speed(rho, s.pressure, s.dp_drho, s.dp_du, sound_speed_min);
  return s;
}

}  // namespace rubble::hydro
