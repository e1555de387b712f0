// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/filling_factor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rubble::hydro {

FillingFactor read_filling_factor(const config::Table& t, double reference_density) {
  FillingFactor start;
  if (reference_density > 0) start.matrix_density = reference_density;
  FillingFactor m = read_params<FillingFactor>(t, filling_factor_params, &start);
  if (!(m.phi0 > 0 && m.phi0 < 1)) t.fail("filling_factor", "expected 0 < filling_factor < 1");
  if (!(m.phi_min < m.phi_max)) t.fail("phi_max", "expected phi_min < phi_max");
  if (!(m.K0 > 0) || !(m.shear_to_bulk > 0)) t.fail("K0", "K0 and shear_to_bulk must be positive");
  return m;
}

double ff_bulk_modulus(const FillingFactor& m, double phi) { return m.K0 * std::pow(phi / m.phi_rbd, m.gamma); }

double ff_compressive_strength(const FillingFactor& m, double phi) {
  if (phi >= m.phi_max) return std::numeric_limits<double>::infinity();
  if (phi <= m.phi_min) return 0.0;
  return m.p_m * std::pow((m.phi_max - m.phi_min) / (m.phi_max - phi) - 1.0, m.delta * std::log(10.0));
}

double ff_tensile_strength(const FillingFactor& m, double phi) {
  return -std::pow(10.0, m.tensile_a + m.tensile_b * phi);
}

double ff_shear_strength(const FillingFactor& m, double phi) {
  double sigma = ff_compressive_strength(m, phi);
  return std::isfinite(sigma) ? std::sqrt(sigma * std::fabs(ff_tensile_strength(m, phi)))
                              : std::numeric_limits<double>::max();
}

double ff_pressure(const FillingFactor& m, double rho, double rho_ref) {
  const double phi = rho / m.matrix_density;
  const double p = ff_bulk_modulus(m, phi) * (rho / rho_ref - 1.0);
  return std::clamp(p, ff_tensile_strength(m, phi), ff_compressive_strength(m, phi));
}

double ff_return(const FillingFactor& m, double rho, double rho_ref) {
  const double phi = rho / m.matrix_density, K = ff_bulk_modulus(m, phi);
  const double p = K * (rho / rho_ref - 1.0);
  const double top = ff_compressive_strength(m, phi), bottom = ff_tensile_strength(m, phi);
  if (p > top) return rho / (1.0 + top / K);
  if (p < bottom) return rho / (1.0 + bottom / K);
  return rho_ref;
}

}  // namespace rubble::hydro
