// SPDX-License-Identifier: GPL-3.0-or-later
// Hydro self-gravity (the shared octree in the momentum equation): the
// acceleration inside a uniform sphere against Newton's shell theorem
// (a = -4/3 π G ρ r), the energy budget of a self-gravitating gas ball with
// the potential energy included, and "only what the scene asks for".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rubble/core/constants.hpp"
#include "rubble/hydro/lattice.hpp"
#include "rubble/hydro/leapfrog.hpp"

using namespace rubble;
using namespace rubble::hydro;

namespace {
// A uniform sphere of radius R on a cubic lattice, density rho, at rest,
// nearly cold ideal gas.
Particles sphere(double R, double rho, int n_side, double u) {
  const double dx = 2 * R / n_side;
  auto pts = cubic_lattice({-R, -R, -R}, {R, R, R}, dx);
  Particles p;
  std::vector<Point> inside;
  for (auto& q : pts)
    if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] < R * R) inside.push_back(q);
  p.resize(inside.size());
  for (std::size_t k = 0; k < inside.size(); ++k) {
    for (int d = 0; d < 3; ++d) p.var(X + d)[k] = inside[k][static_cast<std::size_t>(d)];
    p.var(RHO)[k] = rho;
    p.var(U)[k] = u;
    p.var(H)[k] = 1.3 * dx;
    p.mass[k] = rho * dx * dx * dx;
    p.id[k] = static_cast<std::int64_t>(k);
  }
  return p;
}
}  // namespace

TEST(SelfGravity, UniformSphereFollowsTheShellTheorem) {
  // Gravity alone is the difference of two evaluations, with and without
  // self-gravity. Inside a uniform sphere a = -4/3 π G ρ_eff r, with ρ_eff
  // the lattice's mass over the sphere's volume; particles within 0.8 R
  // (beyond the surface layer's discreteness) agree to 2 % each and 0.5 % on
  // average.
  const double R = 1000.0, rho = 2000.0;
  Particles p = sphere(R, rho, 24, 1e-6);
  double M = 0;
  for (std::size_t i = 0; i < p.n; ++i) M += p.mass[i];
  const double rho_eff = M / (4.0 / 3.0 * M_PI * R * R * R);
  SphSettings s;
  Sph plain(s, {IdealGas{5.0 / 3.0, 0.0}});
  s.self_gravity = true;
  s.gravity.theta = 0.4;
  Sph grav(s, {IdealGas{5.0 / 3.0, 0.0}});
  EXPECT_FALSE(plain.effects().self_gravity);
  EXPECT_TRUE(grav.potential().empty());
  std::vector<double> d0(p.state.size()), d1(p.state.size());
  plain.derivatives(p, p.state.data(), d0.data());
  grav.derivatives(p, p.state.data(), d1.data());
  ASSERT_EQ(grav.potential().size(), p.n);
  double worst = 0, mean = 0;
  int count = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    double r2 = 0, ar = 0;
    for (int d = 0; d < 3; ++d) r2 += p.var(X + d)[i] * p.var(X + d)[i];
    const double r = std::sqrt(r2);
    if (r < 0.2 * R || r > 0.8 * R) continue;
    for (int d = 0; d < 3; ++d) ar += (d1[(VX + d) * p.n + i] - d0[(VX + d) * p.n + i]) * p.var(X + d)[i] / r;
    const double exact = -4.0 / 3.0 * M_PI * constants::G * rho_eff * r;
    const double e = std::abs(ar / exact - 1);
    worst = std::max(worst, e);
    mean += e;
    ++count;
  }
  mean /= count;
  std::printf("%zu particles, %d inside 0.2-0.8 R: mean |a/a_exact - 1| = %.2e, worst %.2e\n", p.n, count, mean, worst);
  EXPECT_LT(worst, 2e-2);
  EXPECT_LT(mean, 5e-3);
  // potential energy against -3/5 G M^2 / R of a uniform sphere (1 % for the lattice)
  EXPECT_NEAR(grav.potential_energy(), -0.6 * constants::G * M * M / R, 1e-2 * 0.6 * constants::G * M * M / R);
  EXPECT_EQ(plain.potential_energy(), 0.0);
}

namespace {
// A self-gravitating collapse of p with the settings s (self-gravity on) to
// t_end: the energy change (E - E0)/|W0|, the kinetic energy at the end over
// |W0|, the steps and particle updates it took.
struct Collapse {
  double dE = 0, kinetic = 0, W0 = 0, W1 = 0, T1 = 0;
  int steps = 0;
  std::uint64_t updates = 0;
};
Collapse collapse(Particles& p, const SphSettings& s, double t_end) {
  Sph sph(s, {IdealGas{5.0 / 3.0, 0.0}});
  Leapfrog lf(sph, p);
  lf.start();
  Totals t0 = totals(p, p.state.data());
  t0.potential_energy = sph.potential_energy();
  Collapse c;
  for (double t = 0; t < t_end; ++c.steps) t += lf.step(t_end - t).dt;
  Totals t1 = totals(p, p.state.data());
  t1.potential_energy = sph.potential_energy();
  c.W0 = t0.potential_energy, c.W1 = t1.potential_energy, c.T1 = t1.kinetic_energy;
  c.dE = (t1.total_energy() - t0.total_energy()) / std::abs(t0.potential_energy);
  c.kinetic = t1.kinetic_energy / std::abs(t0.potential_energy);
  c.updates = lf.updates();
  return c;
}

// Relative energy change (E - E0)/|W0| of a collapsing gas ball followed to
// 0.8 free-fall times with the given acceleration step factor (and time
// bins; the particle updates it took in *updates).
double collapse_energy_error(double acceleration_factor, double fixed_softening, bool correction = true, int bins = 0,
                             std::uint64_t* updates = nullptr) {
  const double R = 1000.0, rho = 2000.0;
  Particles p = sphere(R, rho, 16, 0.0);
  double M = 0;
  for (std::size_t i = 0; i < p.n; ++i) M += p.mass[i];
  const double u = 0.03 * constants::G * M / R;  // a tenth of the virial 0.3 G M / R (gamma 5/3)
  for (std::size_t i = 0; i < p.n; ++i) p.var(U)[i] = u;
  SphSettings s;
  s.self_gravity = true;
  s.acceleration_factor = acceleration_factor;
  s.gravity_softening = fixed_softening;
  s.gravity_softening_correction = correction;
  s.time_bins = bins;
  const double t_ff = std::sqrt(3 * M_PI / (32 * constants::G * rho));
  const Collapse c = collapse(p, s, 0.8 * t_ff);
  std::printf(
      "softening %s, acceleration factor %.3f: %d steps to 0.8 t_ff: kinetic %.3e J, potential %.4e -> %.4e J, "
      "(E - E0)/|W0| = %+.2e\n",
      fixed_softening > 0 ? "fixed"
      : correction        ? "2h (corrected)"
                          : "2h (uncorrected)",
      acceleration_factor, c.steps, c.T1, c.W0, c.W1, c.dE);
  EXPECT_GT(c.kinetic, 0.2);  // it does fall
  if (updates) *updates = c.updates;
  return c.dE;
}
}  // namespace

TEST(SelfGravity, CollapsingGasBallConservesTotalEnergyWithThePotential) {
  // A gas ball with a tenth of the thermal energy of virial equilibrium falls
  // in: kinetic energy grows at the expense of the potential energy. With a
  // fixed softening the total (kinetic + internal + potential) is conserved
  // to the leapfrog's accuracy: the error falls at second order as the step
  // shrinks (a missing or wrong potential energy would not). With softening
  // tied to h, the changing softening does work that the tree's force does
  // not see: without the Price & Monaghan (2007) terms the error is -0.77 %
  // of |W0| whatever the step (it must be above 3e-3 here, so that the test
  // sees the terms matter); with them it is the leapfrog's again, second order.
  const double soft = 2 * 1.3 * 2000.0 / 16;  // the initial 2h
  const double coarse = collapse_energy_error(0.1, soft), fine = collapse_energy_error(0.05, soft);
  EXPECT_LT(std::abs(fine), 5e-4);
  EXPECT_LT(std::abs(fine), std::abs(coarse) / 3);
  const double tied_coarse = collapse_energy_error(0.1, 0.0), tied_fine = collapse_energy_error(0.05, 0.0);
  EXPECT_LT(std::abs(tied_fine), 5e-4);
  EXPECT_LT(std::abs(tied_fine), std::abs(tied_coarse) / 3);
  EXPECT_GT(std::abs(collapse_energy_error(0.05, 0.0, false)), 3e-3);
}

TEST(SelfGravity, CollapsingGasBallWithTimeBinsKeepsTheEnergyBudget) {
  // The collapse of the test above with individual time steps (three bins):
  // the tree's gravity is evaluated for every particle at every substep and
  // added to the active ones, and the softening term of the tied softening
  // reads the inactive neighbours' predicted dh/dt. E + W must keep the
  // global step's budget at the same step factor: measured 8.08e-4 with
  // bins against 8.14e-4 (fixed softening), 9.08e-4 against 9.28e-4 (tied);
  // bounds 1.5 times the measured and at most 1.1 times the global step's.
  // (A homogeneous collapse gives every particle nearly the same step: the
  // bins take 7 % more updates here, the woken and refined substeps.)
  const double soft = 2 * 1.3 * 2000.0 / 16;
  std::uint64_t global_updates = 0, bin_updates = 0;
  const double global_fixed = collapse_energy_error(0.1, soft, true, 0, &global_updates);
  const double bins_fixed = collapse_energy_error(0.1, soft, true, 3, &bin_updates);
  const double global_tied = collapse_energy_error(0.1, 0.0, true, 0);
  const double bins_tied = collapse_energy_error(0.1, 0.0, true, 3);
  std::printf(
      "(E - E0)/|W0|: fixed softening %+.2e global, %+.2e bins; tied %+.2e global, %+.2e bins; "
      "updates %llu global, %llu bins\n",
      global_fixed, bins_fixed, global_tied, bins_tied, static_cast<unsigned long long>(global_updates),
      static_cast<unsigned long long>(bin_updates));
  EXPECT_NE(bin_updates, global_updates);  // the bins did run
  EXPECT_LT(std::abs(bins_fixed), 1.2e-3);
  EXPECT_LT(std::abs(bins_tied), 1.36e-3);
  EXPECT_LT(std::abs(bins_fixed), 1.1 * std::abs(global_fixed));
  EXPECT_LT(std::abs(bins_tied), 1.1 * std::abs(global_tied));
}

namespace {
// A dense core in a diffuse envelope: a ball of radius 400 m at 16000 kg/m^3
// on a 62.5 m lattice inside a shell out to 1000 m at 2000 kg/m^3 on a 125 m
// lattice (equal particle masses), cold ideal gas at rest. The core's
// free-fall time is a third of the envelope's: its particles need short
// steps (acceleration over a smaller h), the envelope's long ones. Followed
// to 0.34 of the envelope's free-fall time (0.96 of the core's); returns
// (E - E0)/|W0| and the updates it took.
double core_collapse_energy_error(int bins, std::uint64_t& updates, double& kinetic_fraction) {
  const double R = 1000.0, Rc = 400.0, rho = 2000.0, rho_c = 8 * rho, dx = 125.0, dxc = dx / 2;
  std::vector<Point> inside;
  std::vector<double> spacing;
  for (auto& q : cubic_lattice({-Rc, -Rc, -Rc}, {Rc, Rc, Rc}, dxc))
    if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] < Rc * Rc) inside.push_back(q), spacing.push_back(dxc);
  for (auto& q : cubic_lattice({-R, -R, -R}, {R, R, R}, dx)) {
    const double r2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    if (r2 >= Rc * Rc && r2 < R * R) inside.push_back(q), spacing.push_back(dx);
  }
  Particles p;
  p.resize(inside.size());
  double M = 0;
  for (std::size_t k = 0; k < inside.size(); ++k) {
    for (int d = 0; d < 3; ++d) p.var(X + d)[k] = inside[k][static_cast<std::size_t>(d)];
    p.var(RHO)[k] = spacing[k] == dx ? rho : rho_c;
    p.var(H)[k] = 1.3 * spacing[k];
    p.mass[k] = rho * dx * dx * dx;
    p.id[k] = static_cast<std::int64_t>(k);
    M += p.mass[k];
  }
  const double u = 0.03 * constants::G * M / R;
  for (std::size_t i = 0; i < p.n; ++i) p.var(U)[i] = u;
  SphSettings s;
  s.self_gravity = true;
  s.acceleration_factor = 0.1;
  s.time_bins = bins;
  const Collapse c = collapse(p, s, 0.34 * std::sqrt(3 * M_PI / (32 * constants::G * rho)));
  updates = c.updates;
  kinetic_fraction = c.kinetic;
  std::printf(
      "core and envelope, %zu particles, %d bins: %d steps, %llu updates, kinetic %.5e of |W0|, "
      "(E - E0)/|W0| = %+.2e\n",
      p.n, bins, c.steps, static_cast<unsigned long long>(updates), kinetic_fraction, c.dE);
  return c.dE;
}
}  // namespace

TEST(SelfGravity, DenseCoreInADiffuseEnvelopeTakesFewerUpdatesWithTimeBins) {
  // Where the step limits differ, time bins save updates: the collapsing
  // dense core steps short, the envelope around it long. Measured: 0.733 of
  // the global step's updates with three bins (the envelope's own limits are
  // 2-4 times the core's, and the limiter keeps the envelope's inner layer
  // near the core's bin); (E - E0)/|W0| +5.66e-4 against +5.54e-4 with one
  // global step; kinetic energy at the end 2.77565e-1 against 2.77589e-1 of
  // |W0| (a relative 8.6e-5). Bounds: the saving to 0.8 (one global step in
  // disguise gives 1 or more), the energy error 1.5 times its measure and
  // within 1.1 times the global step's, the kinetic energy 1.5 times its
  // measured difference.
  std::uint64_t global_updates = 0, bin_updates = 0;
  double global_kinetic = 0, bin_kinetic = 0;
  const double global = core_collapse_energy_error(0, global_updates, global_kinetic);
  const double bins = core_collapse_energy_error(3, bin_updates, bin_kinetic);
  const double saved = static_cast<double>(bin_updates) / static_cast<double>(global_updates);
  std::printf("updates with bins / global: %.3f; energy error %+.2e bins, %+.2e global\n", saved, bins, global);
  EXPECT_GT(global_kinetic, 0.2);  // it does fall
  EXPECT_NEAR(bin_kinetic / global_kinetic, 1.0, 1.3e-4);
  EXPECT_LT(saved, 0.8);
  EXPECT_LT(std::abs(bins), 8.5e-4);
  EXPECT_LT(std::abs(bins), 1.1 * std::abs(global));
}
