// SPDX-License-Identifier: GPL-3.0-or-later
// N-body stage benchmark (docs/performance.md): particle-steps per second of
// the full step (tree gravity with quadrupoles, θ = 0.5, and collision
// detection with merging on) for a cold uniform cloud, at several N and
// thread counts, and the peak resident memory per body; then the tree's
// relative force error at the last state (the same tree settings, softening
// lengths the radii, as `rubble nbody run`) against direct summation on a
// sample of bodies.
//
//   rubble_nbody_bench [--n 1e4,1e5] [--threads 1,2] [--steps 5] [--theta 0.5]
//                      [--model merge|bounce|none] [--softening spline|plummer]
//                      [--filling 0.01] [--sigma 0]
// --filling: the share of the cloud's volume the bodies fill; --sigma: the
// bodies' random velocity per axis, in units of the escape speed from the
// cloud's edge, sqrt(2 G M / R) (0: a cold cloud; the collision-heavy case
// of docs/performance.md is --filling 0.03 --sigma 0.35, about 860 merges
// per step at N = 1e5).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "rubble/core/octree.hpp"
#include "rubble/nbody/nbody.hpp"

using namespace rubble;
using namespace rubble::nbody;

namespace {

// Median and 99th percentile of |a_tree - a_direct| / |a_direct| over every
// k-th body, the tree built as the system builds it.
std::pair<double, double> force_error(const Bodies& b, const octree::GravitySettings& g, std::size_t stride) {
  const std::size_t n = b.m.size();
  octree::Octree tree;
  tree.build(b.x, b.m, b.r, b.r);
  std::vector<double> acc(3 * n);
  tree.gravity(g, acc, {});
  std::vector<double> err;
  for (std::size_t i = 0; i < n; i += stride) {
    double a[3] = {0, 0, 0};
    for (std::size_t j = 0; j < n; ++j) {
      const double d[3] = {b.x[3 * i] - b.x[3 * j], b.x[3 * i + 1] - b.x[3 * j + 1], b.x[3 * i + 2] - b.x[3 * j + 2]};
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (!(r2 > 0)) continue;
      const double k = b.m[j] * octree::pair_kernel(g.softening, r2, std::max(b.r[i], b.r[j])).g;
      for (int c = 0; c < 3; ++c) a[c] -= g.G * k * d[c];
    }
    double e2 = 0, a2 = 0;
    for (int c = 0; c < 3; ++c) {
      e2 += (acc[3 * i + c] - a[c]) * (acc[3 * i + c] - a[c]);
      a2 += a[c] * a[c];
    }
    err.push_back(std::sqrt(e2 / a2));
  }
  std::sort(err.begin(), err.end());
  return {err[err.size() / 2], err[std::min(err.size() - 1, err.size() * 99 / 100)]};
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> ns = {1e4, 1e5}, threads = {1, 2};
  int steps = 5;
  double theta = 0.5;
  std::string model = "merge", softening = "spline";
  double filling = 0.01, sigma = 0;
  for (int a = 1; a < argc; ++a) {
    std::string k = argv[a];
    if (a + 1 >= argc) {
      std::fprintf(stderr,
                   "usage: %s [--n LIST] [--threads LIST] [--steps S] [--theta T] [--model merge|bounce|none] "
                   "[--softening spline|plummer] [--filling F] [--sigma S]\n",
                   argv[0]);
      return 2;
    }
    std::string v = argv[++a];
    if (k == "--n") ns = bench::number_list(v);
    else if (k == "--threads") threads = bench::number_list(v);
    else if (k == "--steps") steps = std::stoi(v);
    else if (k == "--theta") theta = std::stod(v);
    else if (k == "--model") model = v;
    else if (k == "--softening") softening = v;
    else if (k == "--filling") filling = std::stod(v);
    else if (k == "--sigma") sigma = std::stod(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (softening != "spline" && softening != "plummer") {
    std::fprintf(stderr, "--softening: spline or plummer, not %s\n", softening.c_str());
    return 2;
  }
  std::printf(
      "# uniform cloud (filling factor %g %%, velocity dispersion %g escape speeds), tree gravity theta %.2f "
      "quadrupole, %s softening "
      "(the radii), collisions %s; %d steps\n",
      100 * filling, sigma, theta, softening.c_str(), model.c_str(), steps);
  std::printf("%10s %8s %12s %14s %10s %12s %12s\n", "N", "threads", "s/step", "steps/s", "steps/core-s", "collisions",
              "peak B/body");
  for (double nd : ns) {
    const auto n = static_cast<std::size_t>(nd);
    // cloud radius so that the bodies fill `filling` of it
    const double rho = 2000, M = 1e12, rb = std::cbrt(3 * M / n / (4 * M_PI * rho)), R = rb * std::cbrt(n / filling);
    for (double th : threads) {
      omp_set_num_threads(static_cast<int>(th));
      Settings s;
      s.tree.theta = theta;
      s.tree.softening = softening == "spline" ? octree::Softening::spline : octree::Softening::plummer;
      s.collisions = model == "merge"    ? Collisions{Merge{}}
                     : model == "bounce" ? Collisions{Bounce{}}
                                         : Collisions{NoCollisions{}};
      const double v_esc = std::sqrt(2 * s.tree.G * M / R);
      System sys(uniform_cloud(n, M, R, rho, sigma * v_esc, 0.0, 1), s);
      sys.step(1e30);  // warm up
      std::size_t collisions = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < steps; ++k) collisions += sys.step(1e30).collisions;
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps;
      const double rate = static_cast<double>(sys.bodies().size()) / dt;
      std::printf("%10zu %8d %12.4f %14.3e %10.3e %12zu %12.0f\n", n, static_cast<int>(th), dt, rate, rate / th,
                  collisions, bench::peak_rss_bytes() / static_cast<double>(n));
      if (th == threads.back()) {
        const auto [median, p99] = force_error(sys.bodies(), s.tree, std::max<std::size_t>(1, n / 1000));
        std::printf("# N %zu: relative force error against direct summation, median %.2e, 99th percentile %.2e\n", n,
                    median, p99);
      }
    }
  }
  return 0;
}
