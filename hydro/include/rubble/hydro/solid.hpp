// SPDX-License-Identifier: GPL-3.0-or-later
// The solid-body models of a material: at most one strength model (the
// deviatoric stress and its yield limit), one fracture model (damage from
// Weibull flaws) and one porosity model (the distention), each off unless
// the scene turns it on for that material. Every model is one unit under
// models/ that owns its parameters, their defaults, its scene keys and its
// equations; solid_model_registry() lists them, docs/solid.md has the
// equations and docs/development.md says how to add one.
//
// Common to every strength model (Rutz n.d. eqs 6-8, 16; the Jaumann rate
// of Libersky & Petschek 1991):
//   dS/dt = 2 mu (eps' - tr(eps')/3 I) + W S - S W,  eps' = (L + L^T)/2, W = (L - L^T)/2, L = grad v
//   yield limiter  S -> min(1, Y / sqrt(3 J2)) S,  J2 = S:S/2
#pragma once

#include <optional>
#include <utility>
#include <string>
#include <variant>
#include <vector>

#include "rubble/hydro/eos.hpp"
#include "rubble/hydro/models/collins.hpp"
#include "rubble/hydro/models/epsilon_alpha.hpp"
#include "rubble/hydro/models/filling_factor.hpp"
#include "rubble/hydro/models/flaws.hpp"
#include "rubble/hydro/models/grady_kipp.hpp"
#include "rubble/hydro/models/p_alpha.hpp"
#include "rubble/hydro/models/tensor_damage.hpp"
#include "rubble/hydro/models/von_mises.hpp"

namespace rubble::hydro {

/// The models of each kind. Registering a model is adding its struct here:
/// the scene reader, the registry (`rubble hydro models`), /Materials and
/// the yield stress go through these lists.
using Strength = std::variant<VonMises, Collins, FillingFactorStrength>;
using Fracture = std::variant<GradyKipp, TensorDamage>;
using Porosity = std::variant<PAlpha, EpsilonAlpha, FillingFactor>;

/// The name of a material's model of one kind ("none" without one).
template <class Kind>
const char* model_name(const std::optional<Kind>& m) {
  return m ? std::visit([](const auto& x) { return x.name; }, *m) : "none";
}

/// The solid models of one material. The elastic moduli belong to the
/// material: strength uses mu, fracture and P-alpha's elastic branch K.
struct SolidModel {
  double shear_modulus = 0.0;  ///< mu [Pa] ([strength] shear_modulus)
  double bulk_modulus = 0.0;   ///< K [Pa] ([fracture] or [porosity] bulk_modulus; default rho0 dp/drho at rest)
  std::optional<Strength> strength;
  std::optional<Fracture> fracture;
  std::optional<Porosity> porosity;

  const char* strength_name() const { return model_name(strength); }
  const char* fracture_name() const { return model_name(fracture); }
  const char* porosity_name() const { return model_name(porosity); }
  bool has_strength() const { return strength.has_value(); }
  bool fractures() const { return fracture.has_value(); }
  bool scalar_damage() const { return fracture && std::holds_alternative<GradyKipp>(*fracture); }
  bool tensor_damage() const { return fracture && std::holds_alternative<TensorDamage>(*fracture); }
  /// P-alpha or epsilon-alpha: a distention evolved beside the EOS.
  bool porous() const { return p_alpha() || epsilon_alpha(); }
  /// The filling-factor model, which replaces the EOS.
  bool filling() const { return filling_factor() != nullptr; }
  const PAlpha* p_alpha() const { return porosity ? std::get_if<PAlpha>(&*porosity) : nullptr; }
  const EpsilonAlpha* epsilon_alpha() const { return porosity ? std::get_if<EpsilonAlpha>(&*porosity) : nullptr; }
  const FillingFactor* filling_factor() const { return porosity ? std::get_if<FillingFactor>(&*porosity) : nullptr; }
  /// The Weibull flaws of either fracture model (null without fracture).
  const Weibull* flaws() const;
  /// The initial distention of a porous material (1 otherwise).
  double alpha0() const;
  /// Whether compaction adds damage.
  bool compaction_damage() const;
  /// The strength model's cohesion Y0 (0 without one, or for filling_factor).
  double cohesion() const;
  /// Young's modulus E = 9 K mu / (3 K + mu).
  double youngs_modulus() const { return 9.0 * bulk_modulus * shear_modulus / (3.0 * bulk_modulus + shear_modulus); }
};

/// A library material's parameter sets, used when a scene turns a model on
/// (a model the library has no set for starts from its own defaults).
struct SolidDefaults {
  double shear_modulus = 0.0;
  double bulk_modulus = 0.0;
  std::optional<VonMises> von_mises;
  std::optional<Collins> collins;
  std::optional<Weibull> weibull;
  std::optional<PAlpha> p_alpha;
};

/// One registered model: its table, its name, what it evolves and its keys
/// (the model's own and the material's moduli it reads), for `rubble hydro
/// models` and the docs check.
struct SolidModelInfo {
  const char* table;   ///< "strength", "fracture" or "porosity"
  const char* name;    ///< as scenes write `model = "..."`
  const char* fields;  ///< the evolved fields it adds (state-file names)
  std::vector<KeyDoc> keys;
};
const std::vector<SolidModelInfo>& solid_model_registry();

/// [materials.NAME.strength|fracture|porosity] of one material into s (the
/// models whose tables are there), with the library's parameter sets `lib`
/// and the material's EOS for the derived defaults. Errors name the table
/// and the key.
void read_solid_models(const config::Table& material, const SolidDefaults& lib, const EquationOfState& eos,
                       SolidModel& s);

/// The parameters of a material's solid models, for printing and /Materials.
struct SolidParameter {
  std::string key;
  double value;
};
std::vector<SolidParameter> solid_parameters(const SolidModel& s);

/// Yield stress Y(p, D) of the material's strength model at bulk density rho (>= 0; 0 without strength).
double yield_stress(const SolidModel& s, double pressure, double damage, double rho);

/// The shear modulus at density rho (mu(phi) for the filling-factor model).
double shear_modulus_at(const SolidModel& s, double rho);

/// The adiabatic sound speed of a porous material along the path a
/// compression takes: sqrt(dp/drho) with the distention moving with the
/// pressure (P-alpha: along the crush curve for a state on it, the elastic
/// branch otherwise; epsilon-alpha: along alpha(eps_v) on the curve, alpha
/// fixed off it). `state` is the EOS at the matrix density alpha rho with its
/// pressure divided by alpha (dp_drho, dp_du those of the matrix). The
/// frozen-alpha speed (state.sound_speed) is returned where alpha does not move.
double porous_sound_speed(const SolidModel& s, double alpha, double rho, double eps_v, const EosState& state);

}  // namespace rubble::hydro
