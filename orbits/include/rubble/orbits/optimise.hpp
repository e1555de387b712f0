// SPDX-License-Identifier: GPL-3.0-or-later
// Approach-asymptote optimisation (ADRC n.d. III.B) and the resumable sweeps over orbits and lead times. Part of the
// orbit module (rubble/orbits/orbits.hpp includes every part; docs/orbits.md).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "rubble/orbits/cloud.hpp"
#include "rubble/orbits/propagate.hpp"

namespace rubble::orbits {

/// The same cloud turned so that its reference axis (+x) points along a new
/// asymptote (common random numbers across directions).
Debris rotate_cloud(const Debris& reference, const Vec3& axis);

struct SearchSettings {
  double azimuth_step_deg = 15, elevation_step_deg = 15;  ///< grid cells over the sphere
  int starts = 3;                                         ///< local searches from the best cells
  int max_iterations = 60;                                ///< per local search (GSL nmsimplex2)
  bool refine = true;
};

/// A cost over the sphere of directions (azimuth, elevation in degrees) and
/// its minimum: the map at the grid's cell centres (row-major by
/// elevation), the least value after GSL's Nelder-Mead simplex
/// (nmsimplex2, initial step half a cell, stopping at 0.1 deg) from the
/// `starts` best cells, and the grid's largest value.
struct SphereSearch {
  std::vector<double> azimuth_deg, elevation_deg;  ///< grid axes
  std::vector<double> cost;                        ///< [elevation][azimuth]
  double best_azimuth_deg = 0, best_elevation_deg = 0, best_cost = 0;
  double worst_azimuth_deg = 0, worst_elevation_deg = 0, worst_cost = 0;
  int evaluations = 0;
};
SphereSearch minimise_on_sphere(const std::function<double(double az_deg, double el_deg)>& cost,
                                const SearchSettings& s);

/// The cost map over the approach-asymptote sphere and the optimum: the
/// impacting mass fraction, least at `best` and largest at `worst` (grid).
/// Ties are broken by the largest fragment's miss distance (docs/orbits.md):
/// the search minimises fraction + eps R_E / (R_E + d), d the most massive
/// fragment's closest approach and eps half the lightest fragment's share
/// of the mass, so the term orders directions of equal impacting mass (a
/// region where nothing hits, above all) and never outweighs a fragment.
struct AsymptoteSearch {
  std::vector<double> azimuth_deg, elevation_deg;  ///< grid axes
  std::vector<double> fraction;                    ///< [elevation][azimuth]
  double best_azimuth_deg = 0, best_elevation_deg = 0, best_fraction = 1;
  double best_largest_miss = 0;  ///< the most massive fragment's closest approach at `best` [m]
  double worst_azimuth_deg = 0, worst_elevation_deg = 0, worst_fraction = 0;
  int evaluations = 0;
};

/// Grid search and simplex refinement (ADRC n.d. III.B, Fig. 9). The cloud is
/// given with its asymptote along +x and turned for each direction.
AsymptoteSearch search_asymptote(const Propagator& p, const Debris& reference, const SearchSettings& s);

/// `rubble orbits sweep CONFIG.toml`: orbits × lead times × asymptote
/// searches; tasks are spread over MPI ranks (round robin) and use OpenMP
/// inside; each task's numbers come from its own random stream, so results do
/// not depend on the rank or thread count; finished tasks (files under
/// OUT/tasks) are not redone, unless `fresh`; a folder that holds a sweep
/// of another configuration is an error.
struct SweepSummary {
  std::size_t tasks = 0, done_here = 0, skipped = 0;
  std::filesystem::path table;
};
SweepSummary run_sweep(const std::filesystem::path& config, const std::vector<std::string>& overrides,
                       const std::filesystem::path& out_dir, bool fresh = false);

}  // namespace rubble::orbits
