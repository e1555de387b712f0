// SPDX-License-Identifier: GPL-3.0-or-later
// hydro benchmark on a scene: what a user pays per simulated time. Runs a
// scene's leapfrog (untimed up to --after, then --steps timed steps) and
// prints the updates and wall seconds per simulated millisecond, the share of
// the wall time in each part of an evaluation and in the integrator's own
// work (drift, prediction and correction, the bookkeeping), and the time-bin
// histogram: each particle's own step limit (Sph::particle_steps) in
// power-of-two bins above the global step, with the updates per simulated
// millisecond that individual time steps in those bins would take (an upper
// bound on their gain: no limiter, no overhead).
//
//   rubble_hydro_scene_bench SCENE [--set key=value ...] [--threads T] [--steps S] [--after TIME]
//                            [--levels K]
//
// For example the impact (50,785 particles; docs/performance.md):
//   rubble_hydro_scene_bench workflows/scenes/impact_fluid.toml --set "bodies.target.spacing=0.35 m"
//     --set "bodies.impactor.spacing=0.35 m" --set 'bodies.impactor.material="basalt"' --after "40 us"
#include <omp.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "rubble/core/config.hpp"
#include "rubble/core/error.hpp"
#include "rubble/core/units.hpp"
#include "rubble/hydro/integrator.hpp"
#include "rubble/hydro/scene.hpp"

using namespace rubble;
using namespace rubble::hydro;

int main(int argc, char** argv) {
  std::string scene_file;
  std::vector<std::string> sets;
  int threads = omp_get_max_threads(), steps = 32, levels = 8;
  double after = 0.0;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    const bool value = k + 1 < argc;
    if (a == "--set" && value) sets.push_back(argv[++k]);
    else if (a == "--threads" && value) threads = std::atoi(argv[++k]);
    else if (a == "--steps" && value) steps = std::atoi(argv[++k]);
    else if (a == "--levels" && value) levels = std::atoi(argv[++k]);
    else if (a == "--after" && value) after = units::parse_quantity_as(argv[++k], units::time);
    else if (a[0] != '-' && scene_file.empty()) scene_file = a;
    else {
      std::fprintf(stderr,
                   "usage: rubble_hydro_scene_bench SCENE [--set key=value ...] [--threads T] [--steps S] "
                   "[--after TIME] [--levels K]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  if (scene_file.empty() || steps < 1 || threads < 1 || levels < 0) {
    std::fprintf(stderr, "rubble_hydro_scene_bench: give a scene, steps >= 1, threads >= 1, levels >= 0\n");
    return 2;
  }
  omp_set_num_threads(threads);
  try {
    auto doc = config::Document::from_file(scene_file);
    for (const auto& s : sets) doc.apply_override(s);
    const Scene scene = read_scene(doc, scene_file);
    Sph sph = make_sph(scene);
    Particles p = initial_particles(scene, sph);
    LeapfrogIntegrator in(sph, p);
    in.start(0.0);
    double t = 0.0;
    while (t < after) t += in.step(after - t, Criterion::end_time).dt;
    sph.record_particle_steps(true);
    const Sph::Profile before = sph.profile();
    const std::uint64_t updates_before = in.impl().updates();
    using Clock = std::chrono::steady_clock;
    double wall = 0.0, simulated = 0.0, block_updates = 0.0;
    std::vector<double> histogram(static_cast<std::size_t>(levels) + 1, 0.0);
    for (int s = 0; s < steps; ++s) {
      const auto t0 = Clock::now();
      const StepReport r = in.step(std::numeric_limits<double>::infinity(), Criterion::none);
      wall += std::chrono::duration<double>(Clock::now() - t0).count();
      simulated += r.dt;
      // Each particle's bin: the coarsest power-of-two multiple of this step
      // within its own limit (at most `levels` above it).
      for (double own : sph.particle_steps()) {
        int k = 0;
        while (k < levels && std::ldexp(r.dt, k + 1) <= own) ++k;
        histogram[static_cast<std::size_t>(k)] += 1.0 / steps;
        block_updates += r.dt / std::ldexp(r.dt, k);  // this particle's updates over this step's interval
      }
    }
    const Sph::Profile& pr = sph.profile();
    const double updates = static_cast<double>(in.impl().updates() - updates_before), n = static_cast<double>(p.n);
    const double in_eval = (pr.grid - before.grid) + (pr.eos - before.eos) + (pr.prepasses - before.prepasses) +
                           (pr.pairs - before.pairs) + (pr.solid - before.solid) + (pr.gravity - before.gravity);
    const double ms = simulated * 1e3;
    std::printf("scene %s: %zu particles, %d threads, %d steps after t = %.3e s, simulated %.4e s\n",
                scene.name.c_str(), p.n, threads, steps, after, simulated);
    std::printf("  mean step %.3e s; wall %.3f s; updates per core-second %.3e\n", simulated / steps, wall,
                updates / (wall * threads));
    std::printf("  updates per simulated ms %.3e; wall seconds per simulated ms %.3f\n", updates / ms, wall / ms);
    std::printf(
        "  time shares: grid %.1f %%, density+EOS+stress %.1f %%, pre-passes %.1f %%, pair loop %.1f %%, "
        "solid rates %.1f %%, gravity %.1f %%, integrator and bookkeeping %.1f %%\n",
        100 * (pr.grid - before.grid) / wall, 100 * (pr.eos - before.eos) / wall,
        100 * (pr.prepasses - before.prepasses) / wall, 100 * (pr.pairs - before.pairs) / wall,
        100 * (pr.solid - before.solid) / wall, 100 * (pr.gravity - before.gravity) / wall,
        100 * (wall - in_eval) / wall);
    std::printf("  time bins (each particle's own limit over the global step, mean over the steps):\n");
    for (int k = 0; k <= levels; ++k)
      if (histogram[static_cast<std::size_t>(k)] > 0)
        std::printf("    bin +%d (%s%g x the step): %.1f particles (%.2f %%)\n", k, k == levels ? ">= " : "",
                    std::ldexp(1.0, k), histogram[static_cast<std::size_t>(k)],
                    100 * histogram[static_cast<std::size_t>(k)] / n);
    std::printf(
        "  updates per simulated ms with those bins %.3e: %.2f x fewer than one global step "
        "(an upper bound: no limiter, no overhead)\n",
        block_updates / ms, n * steps / block_updates);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rubble_hydro_scene_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
