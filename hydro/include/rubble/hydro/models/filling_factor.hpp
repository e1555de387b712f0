// SPDX-License-Identifier: GPL-3.0-or-later
// Porosity model "filling_factor" and its strength (Sirono 2004; Guettler et
// al. 2009; Geretshauser et al. 2013 eqs 3-7), for highly porous dust
// aggregates. With phi = rho / rho_s the filling factor:
//   p = K(phi) (rho / rho_ref - 1) limited to [T(phi), Sigma(phi)],  K = K0 (phi / phi_RBD)^gamma
//   Sigma(phi) = p_m ((phi_max - phi_min) / (phi_max - phi) - 1)^(Delta ln 10)   (compressive)
//   T(phi) = -10^(a + b phi) Pa                                                 (tensile)
//   Y(phi) = sqrt(Sigma |T|),  mu(phi) = shear_to_bulk K(phi)
// rho_ref, the density of zero pressure, moves on plastic flow (the return
// map). The model replaces the EOS. Defaults: the calibration of Guettler et
// al. 2009 for SiO2 dust. Evolved: rho_ref.
#pragma once

#include <span>
#include <vector>

#include "rubble/hydro/models/input.hpp"
#include "rubble/core/params.hpp"

namespace rubble::hydro {

struct FillingFactor {
  static constexpr const char* name = "filling_factor";
  static constexpr const char* fields = "Distention";
  static constexpr FieldSet evolves{Field::reference_density};                          ///< the state fields it evolves
  static constexpr const char* effect = "filling-factor porosity (Sirono / Guettler)";  ///< for the run log
  double phi0 = 0.0;                                                                    ///< initial filling factor
  double matrix_density = 2000.0;  ///< rho_s [kg/m^3]: the EOS's reference density where it has one
  double K0 = 4.5e3;               ///< K(phi_RBD) [Pa]
  double phi_rbd = 0.15;           ///< the random-ballistic-deposition filling factor
  double gamma = 4.0;              ///< exponent of K(phi)
  double p_m = 260.0;              ///< [Pa]
  double phi_max = 0.58;           ///< Sigma -> infinity
  double phi_min = 0.12;           ///< Sigma = 0
  double delta = 0.58;             ///< Delta of Sigma(phi)
  double tensile_a = 2.8;          ///< T = -10^(a + b phi) Pa
  double tensile_b = 1.48;
  double shear_to_bulk = 0.5;         ///< mu(phi) / K(phi) (rubble's choice; Geretshauser et al. 2013 give no mu)
  static std::vector<KeyDoc> keys();  ///< its scene keys, with the material's moduli it reads
  static FillingFactor read(const ModelInput& in);
  void record(const SolidModel& s, std::vector<SolidParameter>& out) const;  ///< for /Materials
};

/// [strength] model = "filling_factor": Y(phi) and mu(phi) of the material's
/// filling-factor porosity (no keys of its own).
struct FillingFactorStrength {
  static constexpr const char* name = "filling_factor";
  static constexpr const char* fields = "DeviatoricStress";
  static constexpr FieldSet evolves{Field::stress};  ///< the state fields it evolves
  static constexpr const char* effect = "strength (Hooke/Jaumann, filling-factor yield)";  ///< for the run log
  static std::vector<KeyDoc> keys();  ///< its scene keys, with the material's moduli it reads
  static FillingFactorStrength read(const ModelInput& in);
  void record(const SolidModel& s, std::vector<SolidParameter>& out) const;  ///< for /Materials
  double yield(double p, double D, double rho, const SolidModel& s) const;
};

inline constexpr Param<FillingFactor> filling_factor_params[] = {
    {"filling_factor", "1", &FillingFactor::phi0, nullptr, Need::required},
    {"matrix_density", "kg/m^3", &FillingFactor::matrix_density, nullptr, Need::derived,
     "the EOS's reference density, else 2000 kg/m^3"},
    {"K0", "Pa", &FillingFactor::K0},
    {"phi_rbd", "1", &FillingFactor::phi_rbd},
    {"gamma", "1", &FillingFactor::gamma},
    {"p_m", "Pa", &FillingFactor::p_m},
    {"phi_max", "1", &FillingFactor::phi_max},
    {"phi_min", "1", &FillingFactor::phi_min},
    {"delta", "1", &FillingFactor::delta},
    {"tensile_a", "1", &FillingFactor::tensile_a},
    {"tensile_b", "1", &FillingFactor::tensile_b},
    {"shear_to_bulk", "1", &FillingFactor::shear_to_bulk},
};

double ff_bulk_modulus(const FillingFactor& m, double phi);
/// Sigma(phi), infinite at phi >= phi_max.
double ff_compressive_strength(const FillingFactor& m, double phi);
/// T(phi) (negative).
double ff_tensile_strength(const FillingFactor& m, double phi);
double ff_shear_strength(const FillingFactor& m, double phi);
/// The pressure at density rho with the zero-pressure density rho_ref.
double ff_pressure(const FillingFactor& m, double rho, double rho_ref);
/// The zero-pressure density after plastic flow at rho (rho_ref unchanged while elastic).
double ff_return(const FillingFactor& m, double rho, double rho_ref);
/// mu(phi) at density rho.
inline double ff_shear_modulus(const FillingFactor& m, double rho) {
  return m.shear_to_bulk * ff_bulk_modulus(m, rho / m.matrix_density);
}

}  // namespace rubble::hydro
