// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/materials.hpp"

#include <cmath>
#include <utility>

namespace rubble::hydro {
namespace {

// Sound-speed floor for the Tillotson sets: 1 % of the bulk sound speed
// sqrt(A/rho0) (rubble's choice, docs/decisions.md); scenes can change it.
Tillotson tillotson(double rho0, double A, double B, double E0, double E_iv, double E_cv, double a, double b,
                    double alpha, double beta) {
  Tillotson t{rho0, A, B, E0, E_iv, E_cv, a, b, alpha, beta, 0.0, 0.0};
  t.sound_speed_min = 0.01 * std::sqrt(A / rho0);
  return t;
}

// Solid parameters of Rutz n.d. Table 1 (target column). The cohesion and the
// porosity alpha0 vary between that study's runs, so they have no default.
SolidDefaults basalt_solid() {
  SolidDefaults s;
  s.shear_modulus = 2.27e10;
  s.bulk_modulus = 2.67e10;
  Collins c;
  c.friction_angle_intact = 0.982793;
  c.friction_angle_damaged = 0.540419;
  c.yield_max = 3.5e9;
  s.collins = finish_collins(c);
  s.weibull = Weibull{1e61, 16.0};
  PAlpha pa;
  pa.p_e = 1e6;
  pa.p_s = 2.13e8;
  pa.c_e = 100.0;
  s.p_alpha = pa;
  return s;
}

// Rutz n.d. Table 1 (projectile column): mu, K, and the von Mises yield stress
// 276 MPa (the table's Y_M; the yield strength of 6061-T6 aluminium). The
// friction angles are 0 there, which makes Collins's curve constant.
SolidDefaults aluminium_solid() {
  SolidDefaults s;
  s.shear_modulus = 2.69e10;
  s.bulk_modulus = 5.23e10;
  s.von_mises = VonMises{2.76e8};
  return s;
}

std::vector<MaterialEntry> make_library() {
  return {
      {"basalt", "basalt target (Tillotson)",
       "Rutz n.d. (miluphcuda thesis) Table 1, target column; Benz & Asphaug 1999 give the same set with "
       "rho0 = 2700 kg/m^3",
       tillotson(2860.0, 2.67e10, 2.67e10, 4.87e8, 4.72e6, 1.82e7, 0.5, 1.5, 5.0, 5.0), basalt_solid()},
      {"aluminium", "aluminium impactor (Tillotson)", "Rutz n.d. (miluphcuda thesis) Table 1, projectile column",
       tillotson(2700.0, 7.52e10, 6.50e10, 5.0e6, 3.0e6, 1.39e7, 0.5, 1.63, 5.0, 5.0), aluminium_solid()},
      {"granite_core",
       "granite-like core of the contact-binary target (Tillotson)",
       "ADRC n.d. Table 1; rho0 = 2630 kg/m^3, the inner-core bulk density in ADRC n.d.",
       tillotson(2630.0, 7.1e10, 7.5e10, 4.87e8, 4.72e6, 1.82e7, 0.5, 1.5, 5.0, 5.0),
       {}},
      {"granite",
       "granite (Tillotson)",
       "Melosh 1989, Impact Cratering, Table AII.3",
       tillotson(2680.0, 1.8e10, 1.8e10, 1.6e7, 3.5e6, 1.8e7, 0.5, 1.3, 5.0, 5.0),
       {}},
      {"iron",
       "iron, 130 kbar phase (Tillotson)",
       "Tillotson 1962 as tabulated in Melosh 1989, Table AII.3",
       tillotson(7860.0, 1.28e11, 1.05e11, 9.5e6, 1.42e6, 8.45e6, 0.5, 1.5, 5.0, 5.0),
       {}},
      {"nylon",
       "nylon projectile (Tillotson)",
       "Spheral's material library (LLNL/spheral, src/SolidMaterial/MaterialPropertiesLib.py, entry 'nylon'; its "
       "granite, basalt and iron entries are Melosh 1989 Table AII.3's; no primary reference is given for this one, "
       "whose constants are also its 'lucite' entry's)",
       tillotson(1185.0, 1.01e10, 3.38e10, 7.0e6, 2.0e6, 2.4e6, 0.6, 2.0, 10.0, 5.0),
       {}},
      {"ice",
       "pure water ice (Tillotson)",
       "Melosh 1989, Impact Cratering, Table AII.3",
       tillotson(917.0, 9.47e9, 1.33e10, 1.0e7, 7.73e5, 3.04e6, 0.3, 0.1, 10.0, 5.0),
       {}},
      {"silica_dust",
       "monodisperse SiO2 dust aggregate matrix (for the filling-factor model)",
       "Geretshauser et al. 2013 with the calibration of Guettler et al. 2009: rho_s = 2000 kg/m^3; the "
       "Murnaghan entry only carries rho_s and K(phi = 1) = K0 (1/phi_RBD)^4 -- the filling-factor model supplies "
       "the pressure",
       Murnaghan{2000.0, 4.5e3 / (0.15 * 0.15 * 0.15 * 0.15), 4.0, 0.0},
       {}},
      {"water",
       "liquid water (stiffened gas, gamma = 4.4, p_inf = 600 MPa)",
       "Harlow & Amsden 1971; used by Saurel & Abgrall 1999",
       StiffenedGas{4.4, 6e8, 0.0},
       {}},
      {"ideal_gas",
       "ideal gas, gamma = 1.4 (verification problems)",
       "gamma of a diatomic gas",
       IdealGas{1.4, 0.0},
       {}},
  };
}

}  // namespace

const std::vector<MaterialEntry>& material_library() {
  static const std::vector<MaterialEntry> lib = make_library();
  return lib;
}

const MaterialEntry* find_material(std::string_view name) {
  for (const auto& m : material_library())
    if (m.name == name) return &m;
  return nullptr;
}

std::vector<EosParameter> eos_parameters(const EquationOfState& eos) {
  return std::visit(
      [](const auto& e) {
        std::vector<EosParameter> v;
        for (const auto& p : params_of(e)) v.push_back({p.key, e.*p.number, p.unit, p.need != Need::required});
        return v;
      },
      eos);
}

bool set_eos_parameter(EquationOfState& eos, const std::string& key, double value) {
  return std::visit(
      [&](auto& e) {
        for (const auto& p : params_of(e))
          if (key == p.key) {
            e.*p.number = value;
            return true;
          }
        return false;
      },
      eos);
}

std::vector<std::string> eos_models() {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    return std::vector<std::string>{std::variant_alternative_t<I, EquationOfState>::name...};
  }
  (std::make_index_sequence<std::variant_size_v<EquationOfState>>{});
}

bool make_eos(const std::string& model, EquationOfState& out) {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    return ((model == std::variant_alternative_t<I, EquationOfState>::name &&
             (out = std::variant_alternative_t<I, EquationOfState>{}, true)) ||
            ...);
  }
  (std::make_index_sequence<std::variant_size_v<EquationOfState>>{});
}

double reference_density(const EquationOfState& eos) {
  if (auto* t = std::get_if<Tillotson>(&eos)) return t->rho0;
  if (auto* m = std::get_if<Murnaghan>(&eos)) return m->rho0;
  return 0.0;
}

}  // namespace rubble::hydro
