// SPDX-License-Identifier: GPL-3.0-or-later
// Individual time steps (SphSettings::time_bins; docs/hydro.md "Individual
// time steps") against one global step on the verification problems.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "rubble/hydro/leapfrog.hpp"
#include "rubble/hydro/problems.hpp"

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
