// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/eos/murnaghan.hpp"

#include <cmath>

namespace rubble::hydro {

EosState Murnaghan::evaluate(double rho, double) const {
  EosState s;
  double eta = rho / rho0;
  double etan = std::pow(eta, n);
  s.pressure = K0 / n * (etan - 1.0);
  s.dp_drho = K0 / rho0 * etan / eta;  // K0/rho0 * eta^(n-1)
  s.dp_du = 0.0;
  s.sound_speed = eos_sound_speed(rho, s.pressure, s.dp_drho, s.dp_du, sound_speed_min);
  return s;
}

}  // namespace rubble::hydro
