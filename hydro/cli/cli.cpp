// SPDX-License-Identifier: GPL-3.0-or-later
// `rubble hydro materials` and `rubble hydro eos MATERIAL --density --energy`.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <omp.h>

#include "rubble/core/error.hpp"
#include "rubble/core/log.hpp"
#include "rubble/core/progress.hpp"
#include "rubble/core/provenance.hpp"
#include "rubble/core/units.hpp"
#include "rubble/hydro/cli.hpp"
#include "rubble/hydro/materials.hpp"
#include "rubble/hydro/simulation.hpp"

namespace rubble::hydro {
namespace {

struct EosOptions {
  std::string material, density, energy, scene;
};

const MaterialEntry& material_or_error(const std::string& name) {
  const MaterialEntry* m = find_material(name);
  if (m) return *m;
  std::string known;
  for (const auto& e : material_library()) known += (known.empty() ? "" : ", ") + e.name;
  throw InputError("unknown material '" + name + "' (the library has: " + known + ")");
}

double quantity_option(const std::string& text, const units::Dimension& d, const char* option) {
  try {
    return units::parse_quantity_as(text, d);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string(option) + ": " + e.what());
  }
}

void run_eos(const EosOptions& o) {
  MaterialEntry m;
  if (!o.scene.empty()) {  // a material of a scene, with the scene's overrides
    auto doc = config::Document::from_file(o.scene);
    Scene sc = read_scene(doc, o.scene);
    std::string names;
    bool found = false;
    for (const auto& sm : sc.materials) {
      names += (names.empty() ? "" : ", ") + sm.name;
      if (sm.name == o.material) {
        m = MaterialEntry{sm.name, "from " + o.scene, sm.source, sm.eos, {}};
        found = true;
      }
    }
    if (!found) throw InputError(o.scene + ": no material '" + o.material + "' in the scene (it has: " + names + ")");
  } else {
    m = material_or_error(o.material);
  }
  double rho = quantity_option(o.density, units::density, "--density");
  double u = quantity_option(o.energy, units::specific_energy, "--energy");
  if (!(rho > 0)) throw InputError("--density: must be positive, got " + o.density);
  EosState s = evaluate(m.eos, rho, u);
  double rho0 = reference_density(m.eos);
  std::printf("material     %s (%s)\n", m.name.c_str(), std::string(eos_name(m.eos)).c_str());
  std::printf("source       %s\n", m.source.c_str());
  if (rho0 > 0) std::printf("density      %.6g kg/m^3 (rho/rho0 = %.6g)\n", rho, rho / rho0);
  else std::printf("density      %.6g kg/m^3\n", rho);
  std::printf("energy       %.6g J/kg\n", u);
  std::printf("pressure     %.6g Pa\n", s.pressure);
  std::printf("sound speed  %.6g m/s\n", s.sound_speed);
  std::printf("regime       %s\n", std::string(regime_name(s.regime)).c_str());
}

struct RunCliOptions {
  std::string scene, out = "output", until, restart;
  int threads = 0;
  std::vector<std::string> sets;
};

config::Document load_scene(const std::string& file, const std::vector<std::string>& sets) {
  auto doc = config::Document::from_file(file);
  for (const auto& s : sets) doc.apply_override(s);
  return doc;
}

void set_threads(int threads) {
  if (threads < 0) throw InputError("--threads: must be at least 1");
  if (threads > 0) omp_set_num_threads(threads);
}

int run_run(const RunCliOptions& o) {
  set_threads(o.threads);
  auto doc = load_scene(o.scene, o.sets);
  Scene scene = read_scene(doc, o.scene);
  log::banner(current_provenance());
  RunOptions ro;
  ro.out_dir = o.out;
  ro.restart = o.restart;
  if (!o.until.empty()) {
    try {
      ro.until = units::parse_quantity_as(o.until, units::time);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--until: ") + e.what());
    }
    if (!(ro.until > 0)) throw InputError("--until: must be positive");
  }
  RunSummary s = run_scene(scene, doc, ro);
  const char* how = s.end == RunEnd::finished      ? "finished"
                    : s.end == RunEnd::interrupted ? "interrupted"
                    : s.end == RunEnd::step_limit  ? "stopped at run.max_steps"
                                                   : "stopped at run.max_wall_time";
  log::info("run ", how, " at t = ", format_sim_time(s.time), " after ", s.steps, " steps, ", s.evaluations,
            " derivative evaluations, ", format_duration(s.wall_seconds), "; last state ", s.last_state.string());
  if (s.end != RunEnd::finished)
    log::info("continue with: rubble hydro run ", o.scene, " --out ", o.out, " --restart ", s.last_state.string());
  return s.end == RunEnd::interrupted ? 130 : 0;
}

void run_init(const RunCliOptions& o) {
  auto doc = load_scene(o.scene, o.sets);
  Scene scene = read_scene(doc, o.scene);
  Sph sph = make_sph(scene);
  Particles p = initial_particles(scene, sph);
  write_state(o.out, scene, doc, p, sph, nullptr, 0.0, 0);
  log::info("wrote the initial state of '", scene.name, "' (", p.n, " particles) to ", o.out);
}

void run_materials() {
  for (const auto& m : material_library()) {
    std::printf("%-14s %-14s %s\n", m.name.c_str(), std::string(eos_name(m.eos)).c_str(), m.description.c_str());
    std::printf("%-14s %-14s source: %s\n", "", "", m.source.c_str());
    std::string params;
    for (const auto& p : eos_parameters(m.eos)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s = %.4g%s%s", p.key.c_str(), p.value, p.units == "1" ? "" : " ",
                    p.units == "1" ? "" : p.units.c_str());
      params += (params.empty() ? "" : ", ") + std::string(buf);
    }
    std::printf("%-14s %-14s %s\n", "", "", params.c_str());
    // Default solid parameters, used when a scene turns a model on.
    const SolidDefaults& d = m.solid;
    std::string solid;
    auto add = [&](const char* key, double v, const char* unit) {
      if (v == 0.0) return;
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s = %.4g%s%s", key, v, *unit ? " " : "", unit);
      solid += (solid.empty() ? "" : ", ") + std::string(buf);
    };
    add("shear_modulus", d.shear_modulus, "Pa");
    add("bulk_modulus", d.bulk_modulus, "Pa");
    // Each model's set, printed through its own parameter list.
    auto add_set = [&](const auto& params, const auto& set) {
      if (!set) return;
      for (const auto& p : params)
        if (p.number) add(p.key, (*set).*p.number, std::string(p.unit) == "1" ? "" : p.unit);
    };
    add_set(von_mises_params, d.von_mises);
    add_set(collins_params, d.collins);
    add_set(weibull_params, d.weibull);
    add_set(p_alpha_params, d.p_alpha);
    if (!solid.empty()) std::printf("%-14s %-14s solid defaults: %s\n", "", "", solid.c_str());
  }
}

// The registered solid models and their scene keys; --tsv for scripts
// (table, model, key, unit, default per line), checked against docs/scenes.md.
void run_models(bool tsv) {
  // The equations of state ([materials.NAME] eos = "..."), then the solid models.
  std::vector<SolidModelInfo> all;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (all.push_back({"eos", std::variant_alternative_t<I, EquationOfState>::name, "",
                    describe(params_of(std::variant_alternative_t<I, EquationOfState>{}))}),
     ...);
  }
  (std::make_index_sequence<std::variant_size_v<EquationOfState>>{});
  for (const auto& m : solid_model_registry()) all.push_back(m);
  for (const auto& m : all) {
    if (tsv) {
      if (m.keys.empty()) std::printf("%s\t%s\t\t\t\n", m.table, m.name);
      for (const auto& k : m.keys)
        std::printf("%s\t%s\t%s\t%s\t%s\n", m.table, m.name, k.key.c_str(), k.unit.c_str(), k.fallback.c_str());
      continue;
    }
    if (std::string(m.table) == "eos") std::printf("[materials.NAME] eos = \"%s\"\n", m.name);
    else std::printf("[materials.NAME.%s] model = \"%s\"   evolves: %s\n", m.table, m.name, m.fields);
    if (m.keys.empty()) std::printf("    (no keys of its own)\n");
    for (const auto& k : m.keys) std::printf("    %-24s %-8s %s\n", k.key.c_str(), k.unit.c_str(), k.fallback.c_str());
  }
}

}  // namespace

void add_hydro_command(CLI::App& parent, int& exit_code) {
  auto* hydro = parent.add_subcommand("hydro", "SPH fragmentation stage: run scenes, initial states, materials, EOS");
  hydro->require_subcommand(1);

  auto ro = std::make_shared<RunCliOptions>();
  auto* run = hydro->add_subcommand("run",
                                    "Run a scene: state files (with XDMF) at the output times, steps.csv, "
                                    "the resolved scene");
  run->add_option("SCENE", ro->scene, "Scene file (TOML; see docs/scenes.md)")->required();
  run->add_option("--out", ro->out, "Output folder")->capture_default_str();
  run->add_option("--threads", ro->threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)");
  run->add_option("--until", ro->until, "End time instead of the scene's (e.g. \"2 ms\")");
  run->add_option("--restart", ro->restart, "Continue from this state file");
  run->add_option("--set", ro->sets, "Override a scene key: --set key.path=value (repeatable)");
  run->callback([ro, &exit_code] { exit_code = run_run(*ro); });

  auto io = std::make_shared<RunCliOptions>();
  auto* init = hydro->add_subcommand("init", "Build a scene's initial state and write it");
  init->add_option("SCENE", io->scene, "Scene file (TOML)")->required();
  init->add_option("--out", io->out, "State file to write")->required();
  init->add_option("--set", io->sets, "Override a scene key: --set key.path=value (repeatable)");
  init->callback([io] { run_init(*io); });

  auto* mats = hydro->add_subcommand("materials", "List the shipped material library with parameters and sources");
  mats->callback([] { run_materials(); });

  auto tsv = std::make_shared<bool>(false);
  auto* models = hydro->add_subcommand(
      "models",
      "List the equations of state and solid models (strength, fracture, porosity) with their scene keys "
      "and defaults");
  models->add_flag("--tsv", *tsv, "One key per line: table, model, key, unit, default (tab-separated)");
  models->callback([tsv] { run_models(*tsv); });

  auto opts = std::make_shared<EosOptions>();
  auto* eos = hydro->add_subcommand("eos", "Pressure, sound speed and EOS regime of a library material at a state");
  eos->add_option("MATERIAL", opts->material, "Material name (see 'rubble hydro materials')")->required();
  eos->add_option("--density", opts->density, "Density, e.g. 3000 or \"3 g/cm^3\" (SI if no unit)")->required();
  eos->add_option("--energy", opts->energy, "Specific internal energy, e.g. 1e6 or \"1 MJ/kg\"")->required();
  eos->add_option("--scene", opts->scene, "Take MATERIAL from this scene (with its parameter overrides)");
  eos->callback([opts] { run_eos(*opts); });
}

}  // namespace rubble::hydro
