// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/filling_factor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rubble/hydro/materials.hpp"
#include "rubble/hydro/solid.hpp"
#include "step.hpp"

namespace rubble::hydro {

std::vector<KeyDoc> FillingFactor::keys() { return describe<FillingFactor>(filling_factor_params); }

FillingFactor FillingFactor::read(const ModelInput& in) {
  const config::Table& t = in.table;
  if (in.solid.fractures())
    t.fail("model", "the filling-factor model is not combined with [fracture] (its T(phi) is the tensile failure)");
  FillingFactor start;
  const double reference = reference_density(in.eos);
  if (reference > 0) start.matrix_density = reference;
  FillingFactor m = read_params<FillingFactor>(t, filling_factor_params, &start);
  if (!(m.phi0 > 0 && m.phi0 < 1)) t.fail("filling_factor", "expected 0 < filling_factor < 1");
  if (!(m.phi_min < m.phi_max)) t.fail("phi_max", "expected phi_min < phi_max");
  if (!(m.K0 > 0) || !(m.shear_to_bulk > 0)) t.fail("K0", "K0 and shear_to_bulk must be positive");
  return m;
}

void FillingFactor::record(const SolidModel&, std::vector<SolidParameter>& out) const {
  // Prefixed in /Materials, where the EOS's own parameters (K0, gamma, ...) sit beside them.
  out.insert(out.end(), {{"matrix_density", matrix_density},
                         {"filling_factor", phi0},
                         {"ff_K0", K0},
                         {"ff_phi_rbd", phi_rbd},
                         {"ff_gamma", gamma},
                         {"ff_p_m", p_m},
                         {"ff_phi_max", phi_max},
                         {"ff_phi_min", phi_min},
                         {"ff_delta", delta},
                         {"ff_tensile_a", tensile_a},
                         {"ff_tensile_b", tensile_b},
                         {"ff_shear_to_bulk", shear_to_bulk}});
}

std::vector<KeyDoc> FillingFactorStrength::keys() { return {}; }

FillingFactorStrength FillingFactorStrength::read(const ModelInput& in) {
  // Y(phi) and mu(phi) come from [porosity] model = "filling_factor".
  const auto pt = in.material.optional_table("porosity");
  if (!pt || !pt->has("model") || pt->get<std::string>("model") != FillingFactor::name)
    in.table.fail("model",
                  "the filling_factor strength needs [porosity] model = \"filling_factor\" for the same material");
  return {};
}

void FillingFactorStrength::record(const SolidModel&, std::vector<SolidParameter>&) const {}  // Y(phi), mu(phi)

double FillingFactorStrength::yield(double, double, double rho, const SolidModel& s) const {
  const FillingFactor& f = *s.filling_factor();  // read_solid_models makes sure it is there
  return ff_shear_strength(f, rho / f.matrix_density);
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

namespace models {

// Unstressed at t = 0: the zero-pressure density is the density.
void initialise(const FillingFactor&, const ProjectPoint& at) { at.value(Field::reference_density) = at.rho; }

// The zero-pressure density changes only by the plastic return below: its
// rate is zero.
void rates(const FillingFactor&, const RatePoint&) {}

// Plastic flow moves the zero-pressure density (Geretshauser et al. 2010).
bool project(const FillingFactor& m, const ProjectPoint& at) {
  const double rho = at.rho;
  if (!(rho > 0.0) || !std::isfinite(rho)) return false;
  double& r = at.value(Field::reference_density);
  const double nr = ff_return(m, rho, r);
  if (nr == r) return false;
  r = nr;
  return true;
}

}  // namespace models

}  // namespace rubble::hydro
