// SPDX-License-Identifier: GPL-3.0-or-later
// The N-body stage's accuracy-versus-time study (docs/nbody.md, docs/figures/
// nbody_accuracy.{csv,png}): a Plummer sphere (N = 4000, G = M = a = 1,
// Plummer softening 0.01) followed for two crossing times over
// θ × multipole order × time step; for each run the median and 99th
// percentile force error at the start (against direct summation), the
// relative energy error at the end, and the wall time. A direct-summation run
// with the same steps is the reference for the energy error's integration part.
// A second table (FILE's stem + "_block_steps.csv") compares the global
// adaptive step with block steps over the step factor eta.
//
//   rubble_nbody_accuracy [--n 4000] [--csv FILE]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <algorithm>

#include "rubble/nbody/nbody.hpp"

using namespace rubble;
using namespace rubble::nbody;

int main(int argc, char** argv) {
  std::size_t n = 4000;
  std::string csv = "nbody_accuracy.csv";
  for (int a = 1; a + 1 < argc; a += 2) {
    std::string k = argv[a];
    if (k == "--n") n = static_cast<std::size_t>(std::stod(argv[a + 1]));
    else if (k == "--csv") csv = argv[a + 1];
    else {
      std::fprintf(stderr, "usage: %s [--n N] [--csv FILE]\n", argv[0]);
      return 2;
    }
  }
  const double G = 1.0, rv = 16.0 / (3 * M_PI), t_cr = std::sqrt(rv * rv * rv / G), t_end = 2 * t_cr;
  const Bodies ic = plummer_sphere(n, 1.0, 1.0, 1e12, G, 5);
  std::vector<double> ref(3 * n), soft(n, 0.01);
  octree::GravitySettings gs;
  gs.G = G;
  gs.softening = octree::Softening::plummer;
  octree::direct_gravity(gs, ic.x, ic.m, soft, ref, {});

  std::FILE* out = std::fopen(csv.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", csv.c_str());
    return 1;
  }
  std::fprintf(out, "method,theta,order,steps_per_crossing,wall_s,median_force_error,p99_force_error,energy_error\n");
  std::printf("%-7s %5s %5s %6s %9s %11s %11s %11s\n", "method", "theta", "order", "dt", "wall s", "median F", "99% F",
              "|dE/E|");
  struct Case {
    GravityMethod method;
    double theta;
    int order;
  };
  std::vector<Case> cases = {{GravityMethod::direct, 0, 2}};
  for (double th : {0.3, 0.5, 0.7, 0.9})
    for (int order : {0, 2}) cases.push_back({GravityMethod::tree, th, order});
  for (int per : {25, 50, 100})
    for (const auto& c : cases) {
      Settings s;
      s.gravity = c.method;
      s.tree = gs;
      s.tree.theta = c.theta > 0 ? c.theta : 0.5;
      s.tree.order = c.order;
      s.softening_length = 0.01;
      s.collisions = NoCollisions{};
      s.dt = t_cr / per;
      // force error of this configuration at the start
      double med = 0, p99 = 0;
      if (c.method == GravityMethod::tree) {
        octree::Octree tree;
        tree.build(ic.x, ic.m, soft);
        std::vector<double> acc(3 * n);
        tree.gravity(s.tree, acc, {});
        std::vector<double> e(n);
        for (std::size_t i = 0; i < n; ++i) {
          double d2 = 0, r2 = 0;
          for (int k = 0; k < 3; ++k)
            d2 += std::pow(acc[3 * i + k] - ref[3 * i + k], 2), r2 += ref[3 * i + k] * ref[3 * i + k];
          e[i] = std::sqrt(d2 / r2);
        }
        std::sort(e.begin(), e.end());
        med = e[n / 2];
        p99 = e[static_cast<std::size_t>(0.99 * static_cast<double>(n - 1))];
      }
      const auto t0 = std::chrono::steady_clock::now();
      System sys(Bodies(ic), s);
      const double E0 = sys.totals().energy();
      while (sys.time() < t_end * (1 - 1e-12)) sys.step(t_end - sys.time());
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double dE = std::abs(sys.totals().energy() / E0 - 1);
      const char* m = c.method == GravityMethod::direct ? "direct" : "tree";
      std::printf("%-7s %5.2f %5d %6d %9.3f %11.2e %11.2e %11.2e\n", m, c.theta, c.order, per, wall, med, p99, dE);
      std::fprintf(out, "%s,%g,%d,%d,%.6g,%.4g,%.4g,%.4g\n", m, c.theta, c.order, per, wall, med, p99, dE);
    }
  std::fclose(out);

  // Global adaptive step against block steps over the step factor eta (tree,
  // theta 0.5, quadrupoles; bodies of radius 0.05, so that both step criteria
  // act): wall time, force evaluations and energy error at two crossing times.
  const std::string block_csv = csv.substr(0, csv.rfind('.')) + "_block_steps.csv";
  std::FILE* bout = std::fopen(block_csv.c_str(), "w");
  if (!bout) {
    std::fprintf(stderr, "cannot write %s\n", block_csv.c_str());
    return 1;
  }
  std::fprintf(bout, "steps,eta,wall_s,force_evaluations,energy_error\n");
  std::printf("\n%-11s %6s %9s %12s %11s\n", "steps", "eta", "wall s", "evaluations", "|dE/E|");
  const double rb = 0.05, rho = (1.0 / static_cast<double>(n)) / (4.0 / 3.0 * M_PI * rb * rb * rb);
  const Bodies ic_b = plummer_sphere(n, 1.0, 1.0, rho, G, 5);
  // variants: one global step, block steps (6 levels) with the limiter, without it
  for (double eta : {0.06, 0.03, 0.015})
    for (int variant : {0, 1, 2}) {
      const int levels = variant ? 6 : 0;
      Settings s;
      s.tree = gs;
      s.softening_length = 0.01;
      s.collisions = NoCollisions{};
      s.eta = eta;
      s.block_levels = levels;
      s.block_limiter = variant == 1;
      const auto t0 = std::chrono::steady_clock::now();
      System sys(Bodies(ic_b), s);
      const double E0 = sys.totals().energy();
      while (sys.time() < t_end * (1 - 1e-12)) sys.step(t_end - sys.time());
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double dE = std::abs(sys.totals().energy() / E0 - 1);
      const char* m = variant == 0 ? "global" : variant == 1 ? "block" : "block_nolim";
      std::printf("%-11s %6.3f %9.3f %12llu %11.2e\n", m, eta, wall,
                  static_cast<unsigned long long>(sys.force_evaluations()), dE);
      std::fprintf(bout, "%s,%g,%.6g,%llu,%.4g\n", m, eta, wall,
                   static_cast<unsigned long long>(sys.force_evaluations()), dE);
    }
  std::fclose(bout);
  return 0;
}
