// SPDX-License-Identifier: GPL-3.0-or-later
// Noh's implosion in 3-D (gamma = 5/3), a hard case. Reference: the shocked
// gas has density ((gamma+1)/(gamma-1))^3 = 64 behind the shock at r = t/3
// (Noh 1987).
//  - NohStability (default suite): with the standard viscosity the run
//    reaches t = 0.6 without blowing up at the centre: finite values, no
//    time-step collapse, density bounded; the shell's deficit falls from 20
//    to 30 cells per radius.
//  - NohReconstructedStability (default suite): the same with the viscosity
//    on the reconstructed velocity jump and artificial conductivity (Price
//    2008, alpha_u = 1), the scheme for implosions: no viscous heating of the
//    infalling gas, and conduction spreads the wall heating. Its mean shell
//    density at 20 cells per radius (49.2 when written) must stay above 45.
//  - NohDensity (label `validation`): with that scheme, 40 cells per radius
//    (268k particles), the mean density between a quarter and three quarters
//    of the shock radius must be within 15 % of 64. Measured: 49.2 (20
//    cells), 53.4 (30), 55.8 (40); the standard viscosity gives 20.7 (20) and
//    32.7 (30), heating the infalling gas (docs/hydro.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/validation_record.hpp"
#include "rubble/hydro/leapfrog.hpp"
#include "rubble/hydro/problems.hpp"

using namespace rubble::hydro;

namespace {
struct NohResult {
  double mean_shell_density, max_density, dt_first, dt_min, energy_change;
  std::size_t n, shell;
  int steps;
  std::uint64_t updates;
};

NohResult run_noh(int cells, bool reconstruction, int bins = 0) {
  // Radius 1.2: the free outer edge is at 0.6 at the end, well outside the shock.
  auto b = problems::noh(cells, 1.2, 5.0 / 3.0);
  b.settings.time_bins = bins;
  if (reconstruction) {
    b.settings.reconstruction = true;
    b.settings.conductivity = 1.0;
  }
  Sph sph(b.settings, b.materials);
  Leapfrog lf(sph, b.particles);
  const double e0 = totals(b.particles, b.particles.state.data()).total_energy();
  lf.start();
  const double t_end = 0.6;
  NohResult res{0, 0, lf.limit().dt, 1e30, 0, b.particles.n, 0, 0, 0};
  double t = 0;
  while (t < t_end) {
    StepReport r = lf.step(t_end - t, Criterion::end_time);
    if (r.limit.criterion != Criterion::end_time) res.dt_min = std::min(res.dt_min, r.dt);
    t += r.dt;
    ++res.steps;
  }
  res.updates = lf.updates();
  res.energy_change = totals(b.particles, b.particles.state.data()).total_energy() / e0 - 1;
  lf.start();
  const auto& p = b.particles;
  double rs = t / 3.0, sum = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    double r = std::sqrt(p.var(X)[i] * p.var(X)[i] + p.var(Y)[i] * p.var(Y)[i] + p.var(Z)[i] * p.var(Z)[i]);
    double rho = sph.density()[i];
    EXPECT_TRUE(std::isfinite(rho) && std::isfinite(p.var(U)[i])) << i;
    res.max_density = std::max(res.max_density, rho);
    if (r > 0.25 * rs && r < 0.75 * rs) {
      sum += rho;
      ++res.shell;
    }
  }
  res.mean_shell_density = res.shell ? sum / res.shell : 0.0;
  std::printf(
      "Noh%s: N = %zu, %d steps, dt %.2e -> min %.2e; mean density in 0.25-0.75 r_shock = %.2f (exact 64) "
      "from %zu particles, max %.1f; energy change %+.2e, %llu updates%s\n",
      reconstruction ? " (reconstructed viscosity, conductivity)" : "", res.n, res.steps, res.dt_first, res.dt_min,
      res.mean_shell_density, res.shell, res.max_density, res.energy_change,
      static_cast<unsigned long long>(res.updates), bins ? ", time bins" : "");
  return res;
}
}  // namespace

// Bounds 1.5 times the measured values (the standard viscosity at 20 cells
// per radius: largest density 35.9, smallest step 0.30 of the first, shell
// density 20.7 of the exact 64, the known under-resolution of the shell
// with this viscosity; the reconstructed one: 58.3, 0.145, 49.3).
// The standard viscosity's shell converges, slowly: its deficit from 64 is
// 43.3 at 20 cells per radius and 31.3 at 30 (order 0.8; the infalling gas
// is heated less as the shock sharpens). Asserted: the deficit falls by at
// least 1.25 from 20 to 30 cells (measured 1.38), and each shell within
// 10 % of its measure (a regression guard on the plateau).
TEST(Noh, NohStability) {
  const NohResult r = run_noh(20, false), f = run_noh(30, false);  // spacing 0.06, 0.04
  EXPECT_LT(r.max_density, 54.0);
  EXPECT_GT(r.dt_min, 0.2 * r.dt_first);
  EXPECT_NEAR(r.mean_shell_density, 20.7, 0.1 * 20.7) << "the 20-cell shell density";
  const double dc = 64.0 - r.mean_shell_density, df = 64.0 - f.mean_shell_density;
  std::printf("Noh standard viscosity: shell deficit %.2f at 20 cells, %.2f at 30 (ratio %.3f, order %.2f)\n", dc, df,
              dc / df, std::log(dc / df) / std::log(1.5));
  EXPECT_GT(dc / df, 1.25) << "the shell deficit should fall from 20 to 30 cells per radius";
  EXPECT_NEAR(f.mean_shell_density, 32.7, 0.1 * 32.7) << "the 30-cell shell density";
  EXPECT_GT(f.dt_min, 0.2 * f.dt_first);
}

TEST(Noh, NohReconstructedStability) {
  NohResult r = run_noh(20, true);
  EXPECT_LT(r.max_density, 87.0);
  EXPECT_GT(r.dt_min, 0.097 * r.dt_first);
  EXPECT_GT(r.mean_shell_density, 45.0);
}

// Individual time steps (three bins, the limiter at its default gap)
// against one global step, the standard viscosity at 20 cells per radius:
// measured, shell density +0.83 % and largest density +0.83 % of one
// step's, energy change -1.06e-3 (one step: +1.9e-4), 0.350 of the updates
// (the infalling gas, cold and shock-free, sleeps in the coarsest bin).
// Bounds 1.5 times the measures; the share of the updates within 0.4.
TEST(Noh, TimeBinsKeepTheGlobalStepsShell) {
  const NohResult g = run_noh(20, false), b = run_noh(20, false, 3);
  const double saved = static_cast<double>(b.updates) / static_cast<double>(g.updates);
  std::printf("Noh with 3 bins: shell density %+.3f %% of one step's, max %+.3f %%, %.3f of the updates\n",
              100 * (b.mean_shell_density / g.mean_shell_density - 1), 100 * (b.max_density / g.max_density - 1),
              saved);
  EXPECT_NEAR(b.mean_shell_density / g.mean_shell_density, 1.0, 1.25e-2) << "shell density, 3 bins over one step";
  EXPECT_NEAR(b.max_density / g.max_density, 1.0, 1.25e-2) << "largest density, 3 bins over one step";
  EXPECT_LT(std::fabs(b.energy_change), 1.6e-3) << "energy change with three bins";
  EXPECT_LT(saved, 0.4) << "share of the updates one global step needs";
}

// Measured 55.8 (12.8 % below 64); bound 15 %.
TEST(NohValidation, NohDensity) {
  rubble::samples::ValidationRecord record("noh_exact", "40 cells per radius, reconstructed viscosity");
  NohResult r = run_noh(40, true);  // spacing 0.03
  ASSERT_GT(r.shell, 100u);
  record.near("mean post-shock density", r.mean_shell_density, 64.0, 0.15 * 64.0, "exact");
}
