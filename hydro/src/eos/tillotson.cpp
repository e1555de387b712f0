// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/eos/tillotson.hpp"

#include <cmath>

namespace rubble::hydro {

EosState Tillotson::compressed(double rho, double u) const {
  EosState s;
  double eta = rho / rho0, chi = eta - 1.0;
  double omega = 1.0 + u / (E0 * eta * eta);
  s.pressure = (a + b / omega) * rho * u + A * chi + B * chi * chi;
  // d omega/d rho = -2 u / (E0 eta^2 rho); d omega/du = 1/(E0 eta^2)
  s.dp_drho = (a + b / omega) * u + 2.0 * b * u * u / (omega * omega * E0 * eta * eta) + (A + 2.0 * B * chi) / rho0;
  s.dp_du = rho * (a + b / (omega * omega));
  s.regime = EosRegime::compressed;
  return s;
}

EosState Tillotson::expanded(double rho, double u) const {
  EosState s;
  double eta = rho / rho0, chi = eta - 1.0;
  double omega = 1.0 + u / (E0 * eta * eta);
  double z = rho0 / rho - 1.0;
  double dz_drho = -rho0 / (rho * rho);
  double eb = std::exp(-beta * z);
  double G = std::exp(-alpha * z * z);
  double Q = b * rho * u / omega + A * chi * eb;
  double dQ_drho =
      b * u / omega + 2.0 * b * u * u / (omega * omega * E0 * eta * eta) + A * eb * (1.0 / rho0 - beta * chi * dz_drho);
  double dG_drho = G * (-2.0 * alpha * z) * dz_drho;
  s.pressure = a * rho * u + Q * G;
  s.dp_drho = a * u + dQ_drho * G + Q * dG_drho;
  s.dp_du = a * rho + G * b * rho / (omega * omega);
  s.regime = EosRegime::hot_expanded;
  return s;
}

EosState Tillotson::evaluate(double rho, double u) const {
  EosState s;
  if (u < E_cv && rho < rho_limit * rho0) {
    s.regime = EosRegime::below_rho_limit;
  } else if (rho >= rho0 || u <= E_iv) {
    s = compressed(rho, u);
    s.regime = rho >= rho0 ? EosRegime::compressed : EosRegime::cold_expanded;
  } else if (u >= E_cv) {
    s = expanded(rho, u);
  } else {
    EosState c = compressed(rho, u), e = expanded(rho, u);
    double dE = E_cv - E_iv, we = (u - E_iv) / dE, wc = (E_cv - u) / dE;
    s.pressure = we * e.pressure + wc * c.pressure;
    s.dp_drho = we * e.dp_drho + wc * c.dp_drho;
    s.dp_du = (e.pressure - c.pressure) / dE + we * e.dp_du + wc * c.dp_du;
    s.regime = EosRegime::hybrid;
  }
  s.sound_speed = eos_sound_speed(rho, s.pressure, s.dp_drho, s.dp_du, sound_speed_min);
  return s;
}

}  // namespace rubble::hydro
