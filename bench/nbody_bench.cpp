// SPDX-License-Identifier: GPL-3.0-or-later
// N-body stage benchmark (docs/performance.md): particle-steps per second of
// the full step (tree gravity with quadrupoles, θ = 0.5, and collision
// detection with merging on) for a cold uniform cloud, at several N and
// thread counts, and the peak resident memory per body.
//
//   rubble_nbody_bench [--n 1e4,1e5] [--threads 1,2] [--steps 5] [--theta 0.5]
//                      [--model merge|bounce|none]
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "rubble/nbody/nbody.hpp"

using namespace rubble;
using namespace rubble::nbody;


int main(int argc, char** argv) {
  std::vector<double> ns = {1e4, 1e5}, threads = {1, 2};
  int steps = 5;
  double theta = 0.5;
  std::string model = "merge";
  for (int a = 1; a < argc; ++a) {
    std::string k = argv[a];
    if (a + 1 >= argc) {
      std::fprintf(stderr, "usage: %s [--n LIST] [--threads LIST] [--steps S] [--theta T] [--model merge|bounce|none]\n", argv[0]);
      return 2;
    }
    std::string v = argv[++a];
    if (k == "--n") ns = bench::number_list(v);
    else if (k == "--threads") threads = bench::number_list(v);
    else if (k == "--steps") steps = std::stoi(v);
    else if (k == "--theta") theta = std::stod(v);
    else if (k == "--model") model = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  std::printf("# cold uniform cloud (filling factor 1 %%), tree gravity theta %.2f quadrupole, collisions %s; %d steps\n",
              theta, model.c_str(), steps);
  std::printf("%10s %8s %12s %14s %10s %12s %12s\n", "N", "threads", "s/step", "steps/s", "steps/core-s", "collisions",
              "peak B/body");
  for (double nd : ns) {
    const auto n = static_cast<std::size_t>(nd);
    // cloud radius so that the bodies fill 1 % of it
    const double rho = 2000, M = 1e12, rb = std::cbrt(3 * M / n / (4 * M_PI * rho)), R = rb * std::cbrt(n / 0.01);
    for (double th : threads) {
      omp_set_num_threads(static_cast<int>(th));
      Settings s;
      s.tree.theta = theta;
      s.collisions.model = model == "merge" ? CollisionModel::merge : model == "bounce" ? CollisionModel::bounce
                                                                                        : CollisionModel::none;
      System sys(uniform_cloud(n, M, R, rho, 0.0, 0.0, 1), s);
      sys.step(1e30);  // warm up
      std::size_t collisions = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < steps; ++k) collisions += sys.step(1e30).collisions;
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps;
      const double rate = static_cast<double>(sys.bodies().size()) / dt;
      std::printf("%10zu %8d %12.4f %14.3e %10.3e %12zu %12.0f\n", n, static_cast<int>(th), dt, rate, rate / th,
                  collisions, bench::peak_rss_bytes() / static_cast<double>(n));
    }
  }
  return 0;
}
