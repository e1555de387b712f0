// SPDX-License-Identifier: GPL-3.0-or-later
// `rubble nbody` (run, models): options and their checks; the work is nbody::run.
#include "rubble/nbody/cli.hpp"

#include <CLI/CLI.hpp>
#include <omp.h>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rubble/core/config.hpp"
#include "rubble/core/error.hpp"
#include "rubble/core/log.hpp"
#include "rubble/core/provenance.hpp"
#include "rubble/core/units.hpp"
#include "rubble/nbody/nbody.hpp"

namespace rubble::nbody {
namespace fs = std::filesystem;

void add_nbody_command(CLI::App& parent, int& exit_code) {
  auto* nb = parent.add_subcommand("nbody", "N-body reaccumulation stage: tree gravity, collisions, aggregates");
  nb->require_subcommand(1);
  struct Opts {
    std::string input, out = "output", duration;
    int threads = 0;
    std::vector<std::string> sets;
  };
  auto o = std::make_shared<Opts>();
  auto* run_cmd = nb->add_subcommand("run",
                                     "Follow bodies from a rubble-bodies file (INPUT.h5) or a configuration "
                                     "(CONFIG.toml with an [initial] table)");
  run_cmd->add_option("INPUT", o->input, "rubble-bodies file or configuration TOML (docs/nbody.md)")->required();
  run_cmd->add_option("--out", o->out, "Output folder")->capture_default_str();
  run_cmd->add_option("--duration", o->duration, "Time to follow, e.g. 2d or \"10 h\" (overrides run.duration)");
  run_cmd->add_option("--threads", o->threads, "OpenMP threads");
  run_cmd->add_option("--set", o->sets, "Override a configuration key: --set gravity.theta=0.7 (repeatable)");
  run_cmd->callback([o, &exit_code] {
    if (o->threads < 0) throw InputError("--threads: must be at least 1");
    if (o->threads > 0) omp_set_num_threads(o->threads);
    const fs::path in(o->input);
    const bool toml = in.extension() == ".toml";
    auto doc = toml ? config::Document::from_file(in) : config::Document::from_string("", "(defaults)");
    for (const auto& s : o->sets) doc.apply_override(s);
    RunOptions ro;
    ro.out_dir = o->out;
    if (!o->duration.empty()) {
      try {
        ro.duration = units::parse_quantity_as(o->duration, units::time);
      } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--duration: ") + e.what());
      }
      if (!(ro.duration > 0)) throw InputError("--duration: must be positive");
    }
    log::banner(current_provenance());
    RunSummary s = run(doc, toml ? fs::path() : in, ro);
    exit_code = s.interrupted ? 130 : 0;
  });

  auto tsv = std::make_shared<bool>(false);
  auto* models = nb->add_subcommand("models", "List the collision models with their [collisions] keys and defaults");
  models->add_flag("--tsv", *tsv, "One key per line: table, model, key, unit, default (tab-separated)");
  models->callback([tsv] {
    for (const auto& m : collision_model_registry()) {
      if (*tsv) {
        if (m.keys.empty()) std::printf("collisions\t%s\t\t\t\n", m.name);
        for (const auto& k : m.keys)
          std::printf("collisions\t%s\t%s\t%s\t%s\n", m.name, k.key.c_str(), k.unit.c_str(), k.fallback.c_str());
        continue;
      }
      std::printf("[collisions] model = \"%s\"\n", m.name);
      if (m.keys.empty()) std::printf("    (no keys of its own)\n");
      for (const auto& k : m.keys)
        std::printf("    %-24s %-8s %s\n", k.key.c_str(), k.unit.c_str(), k.fallback.c_str());
    }
  });
}

}  // namespace rubble::nbody
