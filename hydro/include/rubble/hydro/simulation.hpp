// SPDX-License-Identifier: GPL-3.0-or-later
// A hydro run: the time loop, state files at the output times, the step log,
// restart, and the safety nets (non-finite values, time-step collapse,
// Ctrl-C, step and wall-time limits).
#pragma once

#include <filesystem>
#include <optional>

#include "rubble/core/config.hpp"
#include "rubble/hydro/integrator.hpp"
#include "rubble/hydro/scene.hpp"

namespace rubble::hydro {

struct RunOptions {
  std::filesystem::path out_dir = "output";
  double until = 0.0;             ///< end time override (0: the scene's)
  std::filesystem::path restart;  ///< state file to continue from
};

/// How a run ended.
enum class RunEnd { finished, interrupted, step_limit, wall_time_limit };

struct RunSummary {
  RunEnd end = RunEnd::finished;
  double time = 0.0;
  std::int64_t steps = 0;
  std::filesystem::path last_state;
  std::size_t evaluations = 0;
  double wall_seconds = 0.0;
};

/// The particles an energy source heats, chosen from the state when its
/// deposition starts, with each one's share of the source's `energy`: particle
/// i gets energy x share_i over the rise time. Subsurface: m_i/M inside the
/// region (the shares sum to 1). Standoff: rays from the device through a
/// gnomonic grid of directions (cells of about the median h at the nearest
/// particle's distance); a cell holding particles passes its flux,
/// neutron_fraction x energy x (cell solid angle)/4 pi, to the particles
/// within max_depth of the cell's nearest one, per unit volume as
/// exp(-depth/e_folding); the shares sum to the intercepted fraction of the
/// yield times neutron_fraction. `intercepted` is the solid angle of the
/// cells holding particles over 4 pi.
struct SourceShares {
  std::vector<std::int64_t> ids;  ///< sorted particle ids
  std::vector<double> share;      ///< aligned with ids
  double intercepted = 1.0;
};
SourceShares source_shares(const EnergySource& e, const Particles& p);

/// Runs a scene (or continues it from a state file) and writes its outputs.
/// Numerical failure writes the last good state and throws RunError.
RunSummary run_scene(const Scene& scene, const config::Document& resolved, const RunOptions& options);

/// Writes a rubble-state file of the current particles (with the leapfrog's
/// derivatives in /Restart when it is one, so that a run continues bit for bit).
void write_state(const std::filesystem::path& path, const Scene& scene, const config::Document& resolved,
                 const Particles& p, Sph& sph, const Integrator* integrator, double time, std::int64_t step);

/// The integrator a scene asks for.
std::unique_ptr<Integrator> make_integrator(const Scene& scene, Sph& sph, Particles& p);

/// The particles, time and step (and restart derivatives if present) of a state file.
struct StateFile {
  Particles particles;
  double time = 0.0;
  std::int64_t step = 0;
  std::optional<std::vector<double>> derivatives;
  TimestepLimit limit;
  /// Individual time steps: each particle's own limit and last step (empty
  /// for one global step).
  std::vector<double> particle_limits, last_steps;
};
StateFile read_state(const std::filesystem::path& path, const Scene& scene);

}  // namespace rubble::hydro
