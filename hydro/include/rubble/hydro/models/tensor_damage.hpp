// SPDX-License-Identifier: GPL-3.0-or-later
// Fracture model "tensor": directional damage from the same Weibull flaws,
// in the style of Spheral (ADRC n.d. eqs 4-5). T = sum_k d_k^(1/3) e_k e_k
// grows along each principal direction e of the activating strain that is
// in tension, dT/dt = sum (c_g / R_s) e e, while that direction has an open
// flaw and e.T.e < (n_active / n_flaws)^(1/3); D = T^3. The activating
// strain is eps = E_pp/2 - p/(3K) I from the pseudo-plastic strain E_pp
// (dE_pp/dt = 2 (eps' - tr(eps')/3 I) in Jaumann form, ADRC n.d. eq. 4) and
// the volumetric elastic strain. Cracks open only under tension:
// sigma = sigma- + sigma+ - sym(D sigma+), sigma+ the tensile principal part
// of -p I + S. T never decreases and stays at most I (the projection).
// Evolved: T ("DamageTensor") and E_pp ("PseudoPlasticStrain").
#pragma once

#include <array>
#include <cstdint>

#include <vector>

#include "rubble/hydro/models/flaws.hpp"

namespace rubble::hydro {

struct TensorDamage {
  static constexpr const char* name = "tensor";
  static constexpr const char* fields = "DamageTensor PseudoPlasticStrain ActiveFlaws TotalFlaws";
  static constexpr FieldSet evolves{Field::damage_tensor, Field::plastic_strain};   ///< the state fields it evolves
  static constexpr const char* effect = "fracture (Weibull flaws, tensor damage)";  ///< for the run log
  Weibull flaws;
  static std::vector<KeyDoc> keys() { return fracture_keys(); }
  static TensorDamage read(const ModelInput& in) { return {read_fracture(in)}; }
  void record(const SolidModel& s, std::vector<SolidParameter>& out) const { record_fracture(flaws, s, out); }
};

/// A symmetric tensor as (xx yy zz xy xz yz).
using SymTensor = std::array<double, 6>;

/// D = T^3 (T's eigenvalues clamped to [0, 1]) and its largest eigenvalue;
/// `full` is D row by row as computed, for the damaged stress.
struct TensorDamageState {
  SymTensor D;
  double largest;
  std::array<double, 9> full;
};
TensorDamageState tensor_damage_state(const SymTensor& T);
/// The largest directional damage d^3, d the largest eigenvalue of T clamped to [0, 1].
double largest_tensor_damage(const SymTensor& T);

/// The damaged stress sigma- + sigma+ - sym(D sigma+) of the undamaged
/// stress -p I + S.
SymTensor tensor_damaged_stress(const SymTensor& S, double pressure, const TensorDamageState& damage);

/// The activating strain of particle i: E_pp (xx yy xy xz yz, traceless),
/// the undamaged pressure and the bulk modulus.
struct ActivatingStrain {
  std::array<double, 5> plastic;
  double pressure;
  double bulk_modulus;
};

/// dT/dt of particle i: `rate` (c_g / R_s) along each tensile, unbroken
/// principal direction of the activating strain that has an open flaw and
/// e.T.e below (n_active / n_flaws)^(1/3).
SymTensor tensor_damage_rate(const SymTensor& T, const SymTensor& D, const ActivatingStrain& strain, double rate,
                             const Particles& p, std::size_t i);
/// The most flaws the activating strain opens along any tensile, unbroken direction.
std::uint32_t tensor_opened_flaws(const SymTensor& D, const ActivatingStrain& strain, const Particles& p,
                                  std::size_t i);

/// The projection after a step: T never decreasing (T - T_old positive
/// semi-definite) and at most I: T = T_old + s inc+, inc+ the positive part
/// of the step's increment and s in [0, 1] the largest factor that keeps the
/// eigenvalues <= 1 (without T_old: T's eigenvalues clamped to [0, 1]).
/// Returns whether T was changed.
bool tensor_damage_project(SymTensor& T, const SymTensor* T_old);

}  // namespace rubble::hydro
