// SPDX-License-Identifier: GPL-3.0-or-later
// Individual time steps (SphSettings::time_bins; docs/hydro.md "Individual
// time steps") against one global step on the verification problems and a
// hard impact (Noh: tests/hydro/test_noh.cpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include "rubble/hydro/leapfrog.hpp"
#include "rubble/hydro/problems.hpp"
#include "rubble/hydro/scene.hpp"

using namespace rubble::hydro;

namespace {
double energy(const Particles& p) { return totals(p, p.state.data()).total_energy(); }

struct SedovRun {
  double l1, energy_change, overshoot;
  std::uint64_t updates, woken;
  int blocks;
  std::vector<double> state;
};

SedovRun run_sedov(int cells, int bins, int gap, double t_end = 0.035, double courant = 0.3) {
  auto b = problems::sedov(cells, 5.0 / 3.0, 1.0);
  b.settings.courant = courant;
  b.settings.time_bins = bins;
  b.settings.time_bin_gap = gap;
  Sph sph(b.settings, b.materials);
  Leapfrog lf(sph, b.particles);
  const double e0 = energy(b.particles);
  lf.start();
  double t = 0;
  int blocks = 0;
  while (t < t_end) t += lf.step(t_end - t, Criterion::end_time).dt, ++blocks;
  std::vector<double> d(b.particles.state.size());
  sph.derivatives(b.particles, b.particles.state.data(), d.data());
  return {problems::sedov_density_l1(b.particles, sph.density(), 5.0 / 3.0, 1.0, t),
          energy(b.particles) / e0 - 1.0,
          lf.overshoot(),
          lf.updates(),
          lf.woken(),
          blocks,
          b.particles.state};
}
}  // namespace

// Sedov's blast (16^3, t = 0.035; Sedov 1959, the L1 density error against
// the similarity solution, problems::sedov_density_l1) with four time bins
// and the limiter (gap 2, a factor 4 between neighbours' steps) against one
// global step: the same error within 0.1 % (measured -0.06 %: 0.2746
// against 0.2748),
// the energy kept to 4.2e-3 (1.5 times the measured +2.8e-3; one global
// step: -4.5e-4), with under a third of the particle updates (measured
// 0.272). The blast runs into cold gas whose own limit puts it in the
// coarsest bin: without the limiter (gap 20) the shock reaches particles
// asleep in a coarser bin than their neighbours', and the run must fail the
// energy check: measured +4.3e-2 (and L1 +2.1 %).
TEST(TimeBins, SedovBlastIntoSleepingGasNeedsTheLimiter) {
  const SedovRun g = run_sedov(16, 0, 2), b = run_sedov(16, 4, 2), off = run_sedov(16, 4, 20);
  const double saved = static_cast<double>(b.updates) / static_cast<double>(g.updates);
  std::printf(
      "Sedov 16^3: one step L1 %.4f, energy %+.2e, %llu updates; 4 bins L1 %.4f (%+.2f %%), energy %+.2e, "
      "%.3f of the updates, %d blocks, %llu steps woken, steps up to %.2f of the own limit; without the "
      "limiter L1 %.4f (%+.1f %%), energy %+.2e\n",
      g.l1, g.energy_change, static_cast<unsigned long long>(g.updates), b.l1, 100 * (b.l1 / g.l1 - 1), b.energy_change,
      saved, b.blocks, static_cast<unsigned long long>(b.woken), b.overshoot, off.l1, 100 * (off.l1 / g.l1 - 1),
      off.energy_change);
  EXPECT_LT(std::fabs(b.l1 / g.l1 - 1), 1e-3) << "relative change of the density error with time bins";
  EXPECT_LT(std::fabs(b.energy_change), 4.2e-3) << "the energy change with time bins";
  EXPECT_LT(saved, 0.33) << "the share of the updates one global step needs";
  EXPECT_GT(b.woken, 0u) << "the limiter should have woken particles ahead of the shock";
  EXPECT_GT(std::fabs(off.energy_change), 4.2e-3) << "without the limiter the blast should fail the energy check";
}

// The same blast (12^3, four bins) and Sod's tube (one grid, so the pair
// loop takes the half lists wherever most particles are active) on 1 and 2
// threads: the same state bit for bit (the limiter's raises are order-free,
// every pair sum has a fixed order).
TEST(TimeBins, OneAndTwoThreadsGiveTheSameState) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const SedovRun one = run_sedov(12, 4, 2, 0.02);
  omp_set_num_threads(2);
  const SedovRun two = run_sedov(12, 4, 2, 0.02);
  omp_set_num_threads(threads);
  ASSERT_EQ(one.state.size(), two.state.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < one.state.size(); ++k) differ += one.state[k] != two.state[k];
  EXPECT_EQ(differ, 0u) << "values that differ between 1 and 2 threads (Sedov)";
  EXPECT_GT(one.woken, 0u);
  auto sod = [](int nthreads) {
    omp_set_num_threads(nthreads);
    auto st = problems::sod(1.0 / 16);
    st.settings.time_bins = 3;
    Sph sph(st.settings, st.materials);
    Leapfrog lf(sph, st.particles);
    lf.start();
    for (int k = 0; k < 6; ++k) lf.step(std::numeric_limits<double>::infinity(), Criterion::none);
    return st.particles.state;
  };
  const std::vector<double> a = sod(1), b = sod(2);
  omp_set_num_threads(threads);
  differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k) differ += a[k] != b[k];
  EXPECT_EQ(differ, 0u) << "values that differ between 1 and 2 threads (Sod)";
}

// Sod's tube (dx = 1/20; Toro 2009's exact solution) with three bins: the
// L1 density error in |x| < 0.5 at t = 0.2 within 0.2 % of one global
// step's (measured +0.12 %: 0.04105 against 0.04100).
TEST(TimeBins, SodKeepsTheGlobalStepsProfile) {
  auto run = [](int bins) {
    auto st = problems::sod(1.0 / 20);
    st.settings.time_bins = bins;
    Sph sph(st.settings, st.materials);
    Leapfrog lf(sph, st.particles);
    lf.start();
    double t = 0;
    while (t < 0.2) t += lf.step(0.2 - t, Criterion::end_time).dt;
    std::vector<double> d(st.particles.state.size());
    sph.derivatives(st.particles, st.particles.state.data(), d.data());
    problems::ExactRiemann ex({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
    double err = 0;
    std::size_t m = 0;
    for (std::size_t i = 0; i < st.particles.n; ++i) {
      const double x = st.particles.var(X)[i];
      if (std::fabs(x) >= 0.5) continue;
      err += std::fabs(sph.density()[i] - ex.sample(x / t).rho), ++m;
    }
    return std::pair{err / static_cast<double>(m), lf.updates()};
  };
  const auto [eg, ug] = run(0);
  const auto [eb, ub] = run(3);
  std::printf("Sod 1/20: one step L1 %.5f (%llu updates), 3 bins L1 %.5f (%llu updates)\n", eg,
              static_cast<unsigned long long>(ug), eb, static_cast<unsigned long long>(ub));
  EXPECT_LT(std::fabs(eb / eg - 1.0), 2e-3) << "relative change of the L1 density error";
}

namespace {
// The elastic P wave (problems::elastic_wave, 30 cells per wavelength):
// the relative L2 error of v_x at t = 0.8 L/c_p and the energy change.
std::array<double, 2> run_elastic_wave(int bins) {
  problems::ElasticColumn col = problems::elastic_wave(30);
  col.settings.time_bins = bins;
  Sph sph(col.settings, col.materials, col.solids);
  Leapfrog lf(sph, col.particles);
  const double e0 = energy(col.particles);
  lf.start();
  const double t_end = 0.8 * col.length / col.wave_speed;
  double t = 0;
  while (t < t_end) t += lf.step(t_end - t, Criterion::end_time).dt;
  return {problems::elastic_wave_error(col, t), energy(col.particles) - e0};
}
}  // namespace

// The elastic P wave (linear elasticity, v_x = A sin(kx) cos(c_p k t); 30
// cells per wavelength): every particle has the same own limit, so every
// block of three bins is one global step and the run must be the global
// step's to the bit (measured: L2 error of v_x 3.1852e-2 both).
TEST(TimeBins, ElasticWaveKeepsTheGlobalStepsError) {
  const auto g = run_elastic_wave(0), b = run_elastic_wave(3);
  std::printf("elastic wave 30 cells: one step L2 %.17g, energy change %+.3e J; 3 bins L2 %.17g, energy %+.3e J\n",
              g[0], g[1], b[0], b[1]);
  EXPECT_EQ(b[0], g[0]) << "the L2 error of v_x with three bins and with one global step";
  EXPECT_EQ(b[1], g[1]) << "the energy change with three bins and with one global step";
}

namespace {
struct ImpactRun {
  double energy0, energy_change, momentum_change, damaged, compacted, min_alpha;
  std::uint64_t updates;
  int steps;
};

// The shipped porous kinetic-impactor scene at the coarse resolution of the
// strength hard cases (1 m target, 0.5 m impactor spacing, 50 % porous,
// cohesion 1 kPa, Grady-Kipp fracture, P-alpha), 6 km/s head-on, 3 ms.
ImpactRun run_impact(int bins, double courant = 0.3) {
  auto file = std::filesystem::path(RUBBLE_SOURCE_DIR) / "workflows/scenes/kinetic_impactor_porous.toml";
  auto doc = rubble::config::Document::from_file(file);
  for (const std::string s : {"bodies.target.spacing=1 m", "bodies.impactor.spacing=0.5 m",
                              "materials.target.porosity.porosity=0.5", "materials.target.strength.cohesion=1 kPa"})
    doc.apply_override(s);
  doc.apply_override("numerics.time_bins=" + std::to_string(bins));
  doc.apply_override("numerics.courant=" + std::to_string(courant));
  Scene scene = read_scene(doc, file);
  Sph sph = make_sph(scene);
  Particles p = initial_particles(scene, sph);
  const Totals t0 = totals(p, p.state.data());
  Leapfrog lf(sph, p);
  lf.start();
  const double t_end = 3e-3;
  double t = 0;
  int steps = 0;
  while (t < t_end) t += lf.step(t_end - t, Criterion::end_time).dt, ++steps;
  const Totals t1 = totals(p, p.state.data());
  const double pz = std::hypot(t0.momentum[0], t0.momentum[1], t0.momentum[2]);
  const double dp =
      std::hypot(t1.momentum[0] - t0.momentum[0], t1.momentum[1] - t0.momentum[1], t1.momentum[2] - t0.momentum[2]);
  const int ia = p.layout[Field::distention];
  double damaged = 0, compacted = 0, min_alpha = 1e30, mass = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    mass += p.mass[i];
    damaged += p.mass[i] * sph.damage(p, p.state.data(), i);
    if (ia >= 0 && p.material[i] == 1) {
      const double a = p.var(ia)[i];
      min_alpha = std::min(min_alpha, a);
      if (a < 1.5) compacted += p.mass[i];
    }
  }
  return {t0.total_energy(), t1.total_energy() / t0.total_energy() - 1,
          dp / pz,           damaged / mass,
          compacted / mass,  min_alpha,
          lf.updates(),      steps};
}
}  // namespace

// A hard impact with individual steps against one global step: the energy
// and momentum budgets, the damaged and the compacted mass. One global step
// keeps momentum to round-off (pair forces are antisymmetric); with bins a
// pair's two forces are summed over different steps, which the impactor's
// arrival (target particles asleep in a coarser bin until their neighbours
// are hit) makes the largest error: measured, momentum 3.91e-3 of the
// impactor's, energy +3.19e-3 (one step: +7.3e-5), damaged mass +6.4e-4,
// compacted mass -2.1 %, 0.648 of the updates. Both budget errors must fall
// as the step does (C = 0.15: 1.79e-3 and +8.3e-4, by 2.51 and 3.86): a
// wrong kick or a missed wake-up would leave an error that does not.
// Bounds 1.5 times the measures (damaged mass: 1e-3; particles whose
// matrix falls below rho_limit lose their shear stress, a switch the bins
// cross at other times than the global step). The falls: the momentum
// error is first order in the step (a pair's two kicks a step apart), so
// at least 2.2 (measured 2.51); the energy's at least 2.5.
TEST(TimeBins, PorousImpactKeepsTheGlobalStepsBudgets) {
  const ImpactRun g = run_impact(0), b = run_impact(3), h = run_impact(3, 0.15);
  for (const auto* r : {&g, &b, &h})
    std::printf(
        "porous impact, %s: %d steps, %llu updates, energy change %+.3e, momentum change %.3e of |p0|, damaged "
        "mass %.6g, compacted (alpha < 1.5) %.6g, min alpha %.4f\n",
        r == &g   ? "one step"
        : r == &b ? "3 bins"
                  : "3 bins, C = 0.15",
        r->steps, static_cast<unsigned long long>(r->updates), r->energy_change, r->momentum_change, r->damaged,
        r->compacted, r->min_alpha);
  EXPECT_LT(g.momentum_change, 1e-12) << "one global step keeps momentum to round-off";
  EXPECT_LT(b.momentum_change, 5.9e-3) << "momentum change with three bins, of the impactor's momentum";
  EXPECT_LT(std::fabs(b.energy_change), 4.5e-3) << "energy change with three bins";
  EXPECT_GT(b.momentum_change / h.momentum_change, 2.2) << "the momentum error must fall with the step";
  EXPECT_GT(std::fabs(b.energy_change / h.energy_change), 2.5) << "the energy error must fall with the step";
  EXPECT_NEAR(b.damaged / g.damaged, 1.0, 1e-3) << "damaged mass with three bins over one step's";
  EXPECT_NEAR(b.compacted / g.compacted, 1.0, 3.2e-2) << "compacted mass with three bins over one step's";
  EXPECT_LT(static_cast<double>(b.updates) / static_cast<double>(g.updates), 0.72) << "share of the updates";
}
