// SPDX-License-Identifier: GPL-3.0-or-later
// [materials.NAME]: equations of state from the library or the scene, and
// the solid models (docs/scenes.md "[materials.NAME]", docs/solid.md).
#include <cmath>

#include "rubble/hydro/materials.hpp"
#include "scene_detail.hpp"

namespace rubble::hydro::scene_detail {

namespace {

std::size_t material_index(Scene& scene, const std::string& name) {
  for (std::size_t k = 0; k < scene.materials.size(); ++k)
    if (scene.materials[k].name == name) return k;
  return scene.materials.size();
}

}  // namespace

// The scene's material `name` (given by `key` of t), taken from the library
// into the scene on first use.
std::size_t body_material(Scene& sc, const config::Table& t, const char* key, const std::string& name) {
  const std::size_t mi = material_index(sc, name);
  if (mi < sc.materials.size()) return mi;
  const MaterialEntry* e = find_material(name);
  if (!e) {
    std::vector<std::string> cands;
    for (const auto& m : sc.materials) cands.push_back(m.name);
    for (const auto& m : material_library()) cands.push_back(m.name);
    std::string hint = config::closest_match(name, cands);
    t.fail(key, "no material '" + name + "' in [materials] or the library" +
                    (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
  }
  sc.materials.push_back({name, name, e->source, e->eos, {}});
  return mi;
}

// A bulk density (`key` of t), by default the material's: rho0, rho0 / alpha0
// when porous, phi0 times the matrix density for the filling-factor model.
double bulk_density(const Scene& sc, const config::Table& t, const char* key, std::size_t mi) {
  const SceneMaterial& m = sc.materials[mi];
  double rho_ref = reference_density(m.eos);
  if (m.solid.porous()) rho_ref /= m.solid.alpha0();
  if (const FillingFactor* f = m.solid.filling_factor()) rho_ref = f->phi0 * f->matrix_density;
  const double rho = rho_ref > 0 ? t.quantity_or(key, units::density, rho_ref) : t.quantity(key, units::density);
  if (!(rho > 0)) t.fail(key, "must be positive");
  return rho;
}

void read_material(Scene& scene, const config::Table& t, const std::string& name) {
  SceneMaterial m;
  m.name = name;
  if (t.has("base")) {
    m.base = t.get<std::string>("base");
    const MaterialEntry* e = find_material(m.base);
    if (!e) {
      std::vector<std::string> names;
      for (const auto& x : material_library()) names.push_back(x.name);
      std::string hint = config::closest_match(m.base, names);
      t.fail("base", "no library material '" + m.base + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                         "; 'rubble hydro materials' lists them");
    }
    m.eos = e->eos;
    m.source = e->source;
    for (const auto& p : eos_parameters(m.eos)) {
      double v = t.quantity_or(p.key, units::parse_unit(p.units).dimension, p.value);
      if (v != p.value) m.source += "; " + p.key + " set by the scene";
      set_eos_parameter(m.eos, p.key, v);
    }
  } else {
    std::string model = t.choice("eos", eos_models());
    make_eos(model, m.eos);
    m.source = "specified in the scene";
    for (const auto& p : eos_parameters(m.eos)) {
      const auto dim = units::parse_unit(p.units).dimension;
      double v = p.optional ? t.quantity_or(p.key, dim, p.value) : t.quantity(p.key, dim);
      set_eos_parameter(m.eos, p.key, v);
    }
  }
  // [materials.<name>.strength|fracture|porosity]: each model is off unless
  // its table is there; parameters default to the library entry's where it
  // has them.
  const MaterialEntry* lib = m.base.empty() ? nullptr : find_material(m.base);
  read_solid_models(t, lib ? lib->solid : SolidDefaults{}, m.eos, m.solid);
  if (m.solid.has_strength()) m.source += std::string("; strength ") + m.solid.strength_name();
  if (m.solid.fractures()) m.source += "; fracture " + std::string(m.solid.fracture_name());
  if (m.solid.porosity) m.source += "; porosity " + std::string(m.solid.porosity_name());
  scene.materials.push_back(std::move(m));
}

}  // namespace rubble::hydro::scene_detail
