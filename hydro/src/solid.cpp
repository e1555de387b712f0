// SPDX-License-Identifier: GPL-3.0-or-later
// The material's solid models: reading their tables, the registry, and the
// queries that dispatch to the model a material has.
#include "rubble/hydro/solid.hpp"

#include <algorithm>
#include <cmath>

#include "rubble/core/units.hpp"
#include "rubble/hydro/materials.hpp"
#include "models/step.hpp"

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

KeyDoc shear_modulus_key() { return {"shear_modulus", "Pa", "required"}; }
KeyDoc bulk_modulus_key() { return {"bulk_modulus", "Pa", "the EOS at rest"}; }
std::vector<KeyDoc> distention_keys() {
  return {{"porosity", "1", "required (or alpha0)"}, {"alpha0", "1", "required (or porosity)"}};
}

void read_shear_modulus(const ModelInput& in) {
  const double lib = in.library.shear_modulus;
  in.solid.shear_modulus = lib > 0.0 ? in.table.quantity_or("shear_modulus", units::pressure, lib)
                                     : in.table.quantity("shear_modulus", units::pressure);
  if (!(in.solid.shear_modulus > 0)) in.table.fail("shear_modulus", "must be positive");
}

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

namespace {

// The registry entries of one kind's models, from its variant.
template <class Kind>
void register_kind(const char* table, std::vector<SolidModelInfo>& out) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (out.push_back({table, std::variant_alternative_t<I, Kind>::name, std::variant_alternative_t<I, Kind>::fields,
                    std::variant_alternative_t<I, Kind>::keys()}),
     ...);
  }
  (std::make_index_sequence<std::variant_size_v<Kind>>{});
}

// [materials.NAME.<table>] model = "...": the model of that name reads its table.
template <class Kind>
void read_kind(const char* table, std::optional<Kind> SolidModel::*member, const config::Table& material,
               const SolidDefaults& lib, const EquationOfState& eos, SolidModel& s) {
  const auto t = material.optional_table(table);
  if (!t) return;
  const std::string name = t->choice("model", alternative_names<Kind>());
  const ModelInput in{*t, material, lib, eos, s};
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (void)((name == std::variant_alternative_t<I, Kind>::name &&
            (s.*member = Kind{std::variant_alternative_t<I, Kind>::read(in)}, true)) ||
           ...);
  }
  (std::make_index_sequence<std::variant_size_v<Kind>>{});
}

}  // namespace

const std::vector<SolidModelInfo>& solid_model_registry() {
  static const std::vector<SolidModelInfo> registry = [] {
    std::vector<SolidModelInfo> r;
    register_kind<Strength>("strength", r);
    register_kind<Fracture>("fracture", r);
    register_kind<Porosity>("porosity", r);
    return r;
  }();
  return registry;
}

void read_solid_models(const config::Table& t, const SolidDefaults& lib, const EquationOfState& eos, SolidModel& s) {
  s = SolidModel{};
  s.shear_modulus = lib.shear_modulus;
  s.bulk_modulus = lib.bulk_modulus;
  read_kind<Strength>("strength", &SolidModel::strength, t, lib, eos, s);
  read_kind<Fracture>("fracture", &SolidModel::fracture, t, lib, eos, s);
  read_kind<Porosity>("porosity", &SolidModel::porosity, t, lib, eos, s);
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
  auto add = [&](const auto& kind) {
    if (kind) std::visit([&](const auto& m) { m.record(s, v); }, *kind);
  };
  add(s.strength);
  add(s.fracture);
  add(s.porosity);
  return v;
}

double yield_stress(const SolidModel& s, double pressure, double damage, double rho) {
  if (!s.strength) return 0.0;
  return std::visit([&](const auto& m) { return m.yield(pressure, damage, rho, s); }, *s.strength);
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

// The strength models' common rate (the Jaumann form of Hooke's law).
void models::jaumann_rate(const double* L, double c, double Axx, double Ayy, double Axy, double Axz, double Ayz,
                          double* out, std::size_t stride) {
  const double exx = L[0], eyy = L[4], ezz = L[8];
  const double exy = 0.5 * (L[1] + L[3]), exz = 0.5 * (L[2] + L[6]), eyz = 0.5 * (L[5] + L[7]);
  const double wxy = 0.5 * (L[1] - L[3]), wxz = 0.5 * (L[2] - L[6]), wyz = 0.5 * (L[5] - L[7]);
  const double tr = (exx + eyy + ezz) / 3.0, Azz = -Axx - Ayy;
  // (W A - A W) with W = [[0, wxy, wxz], [-wxy, 0, wyz], [-wxz, -wyz, 0]].
  out[0] = c * (exx - tr) + 2.0 * (wxy * Axy + wxz * Axz);
  out[stride] = c * (eyy - tr) + 2.0 * (-wxy * Axy + wyz * Ayz);
  out[2 * stride] = c * exy + wxy * (Ayy - Axx) + wxz * Ayz + wyz * Axz;
  out[3 * stride] = c * exz + wxz * (Azz - Axx) + wxy * Ayz - wyz * Axy;
  out[4 * stride] = c * eyz + wyz * (Azz - Ayy) - wxy * Axz - wxz * Axy;
}

}  // namespace rubble::hydro
