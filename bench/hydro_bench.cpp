// SPDX-License-Identifier: GPL-3.0-or-later
// hydro benchmark: particle-updates per second (one update = one particle's
// full derivative evaluation) for N particles at a given neighbour number and
// thread count, per integrator step and per derivative evaluation; and peak
// resident memory per particle, for a chosen effect set.
//
//   rubble_hydro_bench [--n N] [--neighbours K] [--threads T] [--steps S] [--kernel NAME]
//                      [--integrator leapfrog|arkode] [--method TABLE]
//                      [--effects fluid|strength|fracture|porosity|all]
//
// The set-up is a jittered cubic lattice of basalt (Tillotson) at rest with a
// velocity perturbation, so the viscosity is active, in a cube of side 1 m.
// Effects: strength = Collins yield (Rutz n.d. Table 1, Y0 = 1 MPa) with a
// random initial deviatoric stress; fracture = strength + Grady-Kipp flaws;
// porosity = strength + P-alpha (alpha0 = 1.5); all = strength, fracture and
// porosity.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench_args.hpp"
#include "rubble/core/random.hpp"
#include "rubble/hydro/lattice.hpp"
#include "rubble/hydro/integrator.hpp"
#include "rubble/hydro/materials.hpp"

using namespace rubble;
using namespace rubble::hydro;

int main(int argc, char** argv) {
  std::size_t n_target = 100000;
  double neighbours = 100;
  int threads = omp_get_max_threads(), steps = 10;
  std::string kernel = "wendland_c2", integrator = "leapfrog", method = "dormand_prince_5_4", effects = "fluid";
  for (int k = 1; k + 1 < argc; k += 2) {
    std::string a = argv[k];
    if (a == "--n") n_target = std::strtoull(argv[k + 1], nullptr, 10);
    else if (a == "--neighbours") neighbours = std::atof(argv[k + 1]);
    else if (a == "--threads") threads = std::atoi(argv[k + 1]);
    else if (a == "--steps") steps = std::atoi(argv[k + 1]);
    else if (a == "--kernel") kernel = argv[k + 1];
    else if (a == "--integrator") integrator = argv[k + 1];
    else if (a == "--method") method = argv[k + 1];
    else if (a == "--effects") effects = argv[k + 1];
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  omp_set_num_threads(threads);
  int side = static_cast<int>(std::lround(std::cbrt(static_cast<double>(n_target))));
  double dx = 1.0 / side;
  auto pts = cubic_lattice({0, 0, 0}, {1, 1, 1}, dx);
  const auto& basalt = std::get<Tillotson>(find_material("basalt")->eos);
  const SolidDefaults& lib = find_material("basalt")->solid;
  SolidModel solid;
  solid.shear_modulus = lib.shear_modulus;
  solid.bulk_modulus = lib.bulk_modulus;
  if (effects != "fluid") {
    Collins c = *lib.collins;
    c.cohesion = 1e6;
    solid.strength = c;
  }
  if (effects == "fracture" || effects == "all") solid.fracture = GradyKipp{*lib.weibull};
  if (effects == "porosity" || effects == "all") {
    PAlpha pa = *lib.p_alpha;
    pa.alpha0 = 1.5;
    pa.c_0 = std::sqrt(basalt.A / basalt.rho0);
    solid.porosity = pa;
  }
  if (effects != "fluid" && effects != "strength" && effects != "fracture" && effects != "porosity" &&
      effects != "all") {
    std::fprintf(stderr, "unknown effect set %s\n", effects.c_str());
    return 2;
  }
  SphSettings s;
  const Layout layout = effects_of(s, {solid}).layout();
  const double rho = basalt.rho0 / solid.alpha0();
  // neighbours within 2h: (4 pi/3) (2 eta)^3 = K  =>  eta = (3K/(4 pi))^(1/3) / 2
  double eta = 0.5 * std::cbrt(3.0 * neighbours / (4.0 * M_PI));
  Particles p;
  p.resize(pts.size(), layout);
  RandomStreams rs(1);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    auto r = rs.stream("bench", i);
    for (int d = 0; d < 3; ++d) {
      p.var(X + d)[i] = pts[i][static_cast<std::size_t>(d)] + 0.1 * dx * r.uniform(-1, 1);
      p.var(VX + d)[i] = 10.0 * r.normal();
    }
    p.var(RHO)[i] = rho;
    p.var(U)[i] = 1e5;
    p.var(H)[i] = eta * dx;
    p.mass[i] = rho * dx * dx * dx;
    p.id[i] = static_cast<std::int64_t>(i);
    if (layout[Field::stress] >= 0)
      for (int c = 0; c < 5; ++c) p.var(layout[Field::stress] + c)[i] = 1e5 * r.normal();
    if (layout[Field::distention] >= 0) p.var(layout[Field::distention])[i] = solid.alpha0();
  }
  // The lattice is set-up only: freed, so that the peak RSS is the solver's
  // (until 2026-12-16 it stayed alive and added 24 B per particle).
  std::vector<Point>().swap(pts);
  if (layout[Field::damage] >= 0) {
    FlawBody all{solid.flaws(), std::vector<std::size_t>(p.n), 1.0, 0};
    for (std::size_t i = 0; i < p.n; ++i) all.members[i] = i;
    seed_flaws({all}, 1, p);
  }
  p.sort_along_curve();
  if (!parse_kernel(kernel, s.kernel)) {
    std::fprintf(stderr, "unknown kernel %s\n", kernel.c_str());
    return 2;
  }
  Sph sph(s, {basalt}, {solid});
  // Calibrate eta so that the mean neighbour count is the one asked for.
  for (int it = 0; it < 3; ++it) {
    std::vector<double> d(p.state.size());
    sph.derivatives(p, p.state.data(), d.data());
    double mean = static_cast<double>(sph.pair_count()) / static_cast<double>(p.n);
    double f = std::cbrt(neighbours / mean);
    for (std::size_t i = 0; i < p.n; ++i) p.var(H)[i] *= f;
  }
  std::unique_ptr<Integrator> in;
  if (integrator == "arkode") {
    ArkodeSettings a;
    a.method = method;
    in = make_arkode(sph, p, a);
  } else {
    in = std::make_unique<LeapfrogIntegrator>(sph, p);
  }
  in->start(0.0);
  auto t0 = std::chrono::steady_clock::now();
  std::size_t e0 = in->evaluations();
  for (int k = 0; k < steps; ++k) in->step(1.0, Criterion::end_time);
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t evals = in->evaluations() - e0;
  double mean_ngb = static_cast<double>(sph.pair_count()) / static_cast<double>(p.n);
  double rss_bytes = bench::peak_rss_bytes();
  double updates = static_cast<double>(p.n) * static_cast<double>(evals);
  std::printf(
      "N %zu neighbours %.1f kernel %s effects %s threads %d integrator %s steps %d evaluations %zu wall %.3f s | "
      "updates/s %.3e | updates/core-s %.3e | particle-steps/core-s %.3e | peak RSS/N %.0f B | state+work %.0f B\n",
      p.n, mean_ngb, kernel.c_str(), effects.c_str(), threads, (integrator == "arkode" ? method : integrator).c_str(),
      steps, evals, wall, updates / wall, updates / wall / threads, static_cast<double>(p.n) * steps / wall / threads,
      rss_bytes / p.n, p.bytes_per_particle() + sph.bytes_per_particle());
  return 0;
}
