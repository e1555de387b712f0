// SPDX-License-Identifier: GPL-3.0-or-later
// The material's solid models: reading their tables, the registry, and the
// queries that dispatch to the model a material has.
#include "rubble/hydro/solid.hpp"

#include <algorithm>
#include <cmath>

#include "rubble/core/units.hpp"
#include "rubble/hydro/materials.hpp"

namespace rubble::hydro {

const Weibull* SolidModel::flaws() const {
  if (!fracture) return nullptr;
  return std::visit([](const auto& m) { return &m.flaws; }, *fracture);
}

double SolidModel::alpha0() const {
  if (const PAlpha* m = p_alpha()) return m->alpha0;
  if (const EpsilonAlpha* m = epsilon_alpha()) return m->alpha0;
  return 1.0;
}

double SolidModel::cohesion() const {
  if (!strength) return 0.0;
  return std::visit(
      [](const auto& m) {
        if constexpr (requires { m.cohesion; }) return m.cohesion;
        else return 0.0;
      },
      *strength);
}

bool SolidModel::compaction_damage() const {
  if (const PAlpha* m = p_alpha()) return m->compaction_damage;
  if (const EpsilonAlpha* m = epsilon_alpha()) return m->compaction_damage;
  return false;
}

namespace {

// The keys every strength model but filling_factor reads for the material.
const KeyDoc shear_modulus_key{"shear_modulus", "Pa", "required"};
const KeyDoc bulk_modulus_key{"bulk_modulus", "Pa", "the EOS at rest"};
const KeyDoc distention_keys[] = {{"porosity", "1", "required (or alpha0)"}, {"alpha0", "1", "required (or porosity)"}};

template <class M>
std::vector<KeyDoc> keys(std::span<const Param<M>> ps, std::initializer_list<KeyDoc> before,
                         std::initializer_list<KeyDoc> after = {}) {
  std::vector<KeyDoc> v(before);
  for (auto& k : describe(ps)) v.push_back(k);
  v.insert(v.end(), after);
  return v;
}

std::vector<SolidModelInfo> make_registry() {
  return {
      {"strength", VonMises::name, "DeviatoricStress", keys<VonMises>(von_mises_params, {shear_modulus_key})},
      {"strength", Collins::name, "DeviatoricStress", keys<Collins>(collins_params, {shear_modulus_key})},
      {"strength", FillingFactorStrength::name, "DeviatoricStress", {}},
      {"fracture", GradyKipp::name, "Damage ActiveFlaws TotalFlaws",
       keys<Weibull>(weibull_params, {}, {bulk_modulus_key})},
      {"fracture", TensorDamage::name, "DamageTensor PseudoPlasticStrain ActiveFlaws TotalFlaws",
       keys<Weibull>(weibull_params, {}, {bulk_modulus_key})},
      {"porosity", PAlpha::name, "Distention",
       keys<PAlpha>(p_alpha_params, {distention_keys[0], distention_keys[1]}, {bulk_modulus_key})},
      {"porosity", EpsilonAlpha::name, "Distention",
       keys<EpsilonAlpha>(epsilon_alpha_params, {distention_keys[0], distention_keys[1]})},
      {"porosity", FillingFactor::name, "Distention", keys<FillingFactor>(filling_factor_params, {})},
  };
}

// alpha0 of [porosity]: `porosity` phi (alpha0 = 1/(1 - phi)) or `alpha0`.
double read_distention(const config::Table& t) {
  if (t.has("porosity") && t.has("alpha0")) t.fail("porosity", "give 'porosity' or 'alpha0', not both");
  double alpha0;
  if (t.has("porosity")) {
    double phi = t.get<double>("porosity");
    if (phi < 0 || phi >= 1) t.fail("porosity", "expected 0 <= porosity < 1");
    alpha0 = 1.0 / (1.0 - phi);
  } else {
    alpha0 = t.get<double>("alpha0");
  }
  if (alpha0 < 1) t.fail("alpha0", "the distention is at least 1");
  return alpha0;
}

template <class M>
const M* library_set(const std::optional<M>& m) {
  return m ? &*m : nullptr;
}

}  // namespace

const std::vector<SolidModelInfo>& solid_model_registry() {
  static const std::vector<SolidModelInfo> registry = make_registry();
  return registry;
}

void read_solid_models(const config::Table& t, const SolidDefaults& lib, const EquationOfState& eos, SolidModel& s) {
  s = SolidModel{};
  s.shear_modulus = lib.shear_modulus;
  s.bulk_modulus = lib.bulk_modulus;
  if (auto st = t.optional_table("strength")) {
    const YieldModel model = st->choice("model", yield_models);
    if (model == YieldModel::filling_factor) {
      // Y(phi) and mu(phi) come from [porosity] model = "filling_factor".
      const auto pt = t.optional_table("porosity");
      if (!pt || !pt->has("model") || pt->get<std::string>("model") != FillingFactor::name)
        st->fail("model",
                 "the filling_factor strength needs [porosity] model = \"filling_factor\" for the same material");
      s.strength = FillingFactorStrength{};
    } else {
      s.shear_modulus = lib.shear_modulus > 0.0 ? st->quantity_or("shear_modulus", units::pressure, lib.shear_modulus)
                                                : st->quantity("shear_modulus", units::pressure);
      if (!(s.shear_modulus > 0)) st->fail("shear_modulus", "must be positive");
      if (model == YieldModel::von_mises) s.strength = read_von_mises(*st, library_set(lib.von_mises));
      else s.strength = read_collins(*st, library_set(lib.collins));
    }
  }
  if (auto ft = t.optional_table("fracture")) {
    const FractureModel model = ft->choice("model", fracture_models);
    const Weibull w = read_weibull(*ft, library_set(lib.weibull));
    s.bulk_modulus = ft->quantity_or("bulk_modulus", units::pressure, s.bulk_modulus);
    if (!s.has_strength())
      ft->fail("model", "fracture needs [strength] for the same material (the flaws open under its stress)");
    if (model == FractureModel::grady_kipp) s.fracture = GradyKipp{w};
    else s.fracture = TensorDamage{w};
  }
  if (auto pt = t.optional_table("porosity")) {
    const PorosityModel model = pt->choice("model", porosity_models);
    if (model == PorosityModel::filling_factor) {
      if (s.fractures())
        pt->fail("model",
                 "the filling-factor model is not combined with [fracture] (its T(phi) is the tensile failure)");
      s.porosity = read_filling_factor(*pt, reference_density(eos));
      return;  // it replaces the EOS: nothing below applies
    }
    const double alpha0 = read_distention(*pt);
    if (model == PorosityModel::p_alpha) {
      s.porosity = read_p_alpha(*pt, library_set(lib.p_alpha), alpha0);
      s.bulk_modulus = pt->quantity_or("bulk_modulus", units::pressure, s.bulk_modulus);
    } else {
      s.porosity = read_epsilon_alpha(*pt, alpha0);
    }
  }
  // The matrix at rest gives what the scene leaves out: c_0 and K.
  PAlpha* pa = s.porosity ? std::get_if<PAlpha>(&*s.porosity) : nullptr;
  EpsilonAlpha* ea = s.porosity ? std::get_if<EpsilonAlpha>(&*s.porosity) : nullptr;
  double* c_0 = pa ? &pa->c_0 : ea && ea->c_e > 0 ? &ea->c_0 : nullptr;  // the models with an elastic branch
  const double c_e = pa ? pa->c_e : ea ? ea->c_e : 0.0;
  const double rho0 = reference_density(eos);
  if ((pa || s.fractures() || c_0) && rho0 > 0) {
    EosState e0 = evaluate(eos, rho0, 0.0);
    if (c_0 && *c_0 == 0.0) *c_0 = std::sqrt(std::max(e0.dp_drho, 0.0));
    if (s.bulk_modulus == 0.0) s.bulk_modulus = rho0 * e0.dp_drho;
  }
  if ((pa || s.fractures()) && !(s.bulk_modulus > 0))
    t.fail(pa ? "porosity" : "fracture", "needs 'bulk_modulus' (the EOS has no reference density to derive it)");
  if (c_0 && !(*c_0 > c_e))
    t.fail("porosity", "c_0 (the matrix sound speed, " + std::to_string(*c_0) + " m/s) must exceed c_e");
}

std::vector<SolidParameter> solid_parameters(const SolidModel& s) {
  std::vector<SolidParameter> v;
  if (s.strength) {
    if (const auto* m = std::get_if<VonMises>(&*s.strength)) {
      v.push_back({"shear_modulus", s.shear_modulus});
      v.push_back({"cohesion", m->cohesion});
    } else if (const auto* c = std::get_if<Collins>(&*s.strength)) {
      v.push_back({"shear_modulus", s.shear_modulus});
      v.push_back({"cohesion", c->cohesion});
      v.push_back({"friction_intact", c->friction_intact});
      v.push_back({"friction_damaged", c->friction_damaged});
      v.push_back({"yield_max", c->yield_max});
    }  // filling_factor: Y(phi), mu(phi)
  }
  if (const Weibull* w = s.flaws()) {
    v.push_back({"bulk_modulus", s.bulk_modulus});
    v.push_back({"weibull_k", w->weibull_k});
    v.push_back({"weibull_m", w->weibull_m});
    v.push_back({"initial_damage", w->initial_damage});
  }
  if (const FillingFactor* f = s.filling_factor())
    // Prefixed in /Materials, where the EOS's own parameters (K0, gamma, ...) sit beside them.
    v.insert(v.end(), {{"matrix_density", f->matrix_density},
                       {"filling_factor", f->phi0},
                       {"ff_K0", f->K0},
                       {"ff_phi_rbd", f->phi_rbd},
                       {"ff_gamma", f->gamma},
                       {"ff_p_m", f->p_m},
                       {"ff_phi_max", f->phi_max},
                       {"ff_phi_min", f->phi_min},
                       {"ff_delta", f->delta},
                       {"ff_tensile_a", f->tensile_a},
                       {"ff_tensile_b", f->tensile_b},
                       {"ff_shear_to_bulk", f->shear_to_bulk}});
  if (const EpsilonAlpha* e = s.epsilon_alpha()) {
    v.push_back({"alpha0", e->alpha0});
    v.push_back({"eps_e", e->eps_e});
    v.push_back({"kappa", e->kappa});
    v.push_back({"alpha_x", e->alpha_x});
    if (e->c_e > 0.0) v.insert(v.end(), {{"c_e", e->c_e}, {"c_0", e->c_0}});
    v.push_back({"compaction_damage", e->compaction_damage ? 1.0 : 0.0});
  }
  if (const PAlpha* a = s.p_alpha()) {
    v.push_back({"alpha0", a->alpha0});
    v.push_back({"alpha_e", a->alpha_elastic()});
    v.push_back({"p_e", a->p_e});
    v.push_back({"p_s", a->p_s});
    v.push_back({"c_e", a->c_e});
    v.push_back({"c_0", a->c_0});
    v.push_back({"compaction_damage", a->compaction_damage ? 1.0 : 0.0});
  }
  return v;
}

double yield_stress(const SolidModel& s, double pressure, double damage, double rho) {
  if (!s.strength) return 0.0;
  if (const auto* m = std::get_if<VonMises>(&*s.strength)) return yield_stress(*m, pressure, damage);
  if (const auto* m = std::get_if<Collins>(&*s.strength)) return yield_stress(*m, pressure, damage);
  const FillingFactor* f = s.filling_factor();
  return f ? ff_shear_strength(*f, rho / f->matrix_density) : 0.0;
}

double shear_modulus_at(const SolidModel& s, double rho) {
  const FillingFactor* f = s.filling_factor();
  return f ? ff_shear_modulus(*f, rho) : s.shear_modulus;
}

double porous_sound_speed(const SolidModel& s, double alpha, double rho, double eps_v, const EosState& state) {
  double c2 = -1.0;
  if (const PAlpha* m = s.p_alpha()) c2 = p_alpha_sound_speed_squared(*m, s.bulk_modulus, alpha, rho, state);
  else if (const EpsilonAlpha* m = s.epsilon_alpha())
    c2 = epsilon_alpha_sound_speed_squared(*m, alpha, rho, eps_v, state);
  return c2 > 0.0 && std::isfinite(c2) ? std::min(std::sqrt(c2), state.sound_speed) : state.sound_speed;
}

}  // namespace rubble::hydro
