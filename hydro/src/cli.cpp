// SPDX-License-Identifier: GPL-3.0-or-later
// `rubble hydro materials` and `rubble hydro eos MATERIAL --density --energy`.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "rubble/core/error.hpp"
#include "rubble/core/units.hpp"
#include "rubble/hydro/hydro.hpp"
#include "rubble/hydro/materials.hpp"

namespace rubble::hydro {
namespace {

struct EosOptions {
  std::string material, density, energy;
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
  const MaterialEntry& m = material_or_error(o.material);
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
  }
}

}  // namespace

void add_hydro_command(CLI::App& parent) {
  auto* hydro = parent.add_subcommand("hydro", "SPH fragmentation stage: material library and equations of state");
  hydro->require_subcommand(1);

  auto* mats = hydro->add_subcommand("materials", "List the shipped material library with parameters and sources");
  mats->callback([] { run_materials(); });

  auto opts = std::make_shared<EosOptions>();
  auto* eos = hydro->add_subcommand("eos", "Pressure, sound speed and EOS regime of a library material at a state");
  eos->add_option("MATERIAL", opts->material, "Material name (see 'rubble hydro materials')")->required();
  eos->add_option("--density", opts->density, "Density, e.g. 3000 or \"3 g/cm^3\" (SI if no unit)")->required();
  eos->add_option("--energy", opts->energy, "Specific internal energy, e.g. 1e6 or \"1 MJ/kg\"")->required();
  eos->callback([opts] { run_eos(*opts); });
}

}  // namespace rubble::hydro
