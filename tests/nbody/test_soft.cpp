// SPDX-License-Identifier: GPL-3.0-or-later
// Soft-sphere contacts and cohesive springs: the linear spring-dashpot's
// coefficient of restitution and contact time (exact for the linear model),
// energy conservation without damping, Coulomb friction, spring breaking, and
// a self-gravitating rubble pile that settles; in each, the energy budget
// E + D = E0 with D the dashpots' work, the friction's (Coulomb force over
// the slip) and the energy of springs that break.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "rubble/nbody/nbody.hpp"

using namespace rubble;
using namespace rubble::nbody;

namespace {
Settings soft(double E, double en) {
  Settings s;
  s.gravity = GravityMethod::none;
  SoftSphere contact;
  contact.youngs_modulus = E;
  contact.restitution_normal = en;
  s.collisions = contact;
  return s;
}
Bodies head_on(double speed) {
  Bodies b;
  const double x1[3] = {0, 0, 0}, v1[3] = {speed / 2, 0, 0}, x2[3] = {2.5, 0, 0}, v2[3] = {-speed / 2, 0, 0};
  b.add(x1, v1, 1.0, 1.0, 0);
  b.add(x2, v2, 1.0, 1.0, 1);
  return b;
}
}  // namespace

TEST(Soft, HeadOnContactHasTheRequestedRestitutionAndDuration) {
  // Linear spring-dashpot (k = E r_i r_j/(r_i + r_j) = E/2, mu = 1/2): the
  // restitution is exactly eps for the damping 2 zeta sqrt(mu k) with
  // zeta = -ln eps / sqrt(pi^2 + ln^2 eps), and the contact lasts
  // pi / sqrt(k/mu (1 - zeta^2)). The step is a twentieth of the undamped
  // contact time, so the bound is a few per cent.
  for (double en : {1.0, 0.8, 0.5, 0.2}) {
    Settings s = soft(1e4, en);
    System sys(head_on(1.0), s);
    const double E0 = sys.totals().energy();
    double t_in = -1, t_out = -1;
    while (sys.time() < 5.0) {
      sys.step(1e30);
      const double gap = sys.bodies().x[3] - sys.bodies().x[0] - 2.0;
      if (gap < 0 && t_in < 0) t_in = sys.time();
      if (gap > 0 && t_in > 0 && t_out < 0) t_out = sys.time();
    }
    const double u = sys.bodies().v[3] - sys.bodies().v[0];
    const double k = 1e4 / 2, mu = 0.5, l = std::log(en), zeta = en < 1 ? -l / std::sqrt(M_PI * M_PI + l * l) : 0.0;
    const double tc = M_PI / std::sqrt(k / mu * (1 - zeta * zeta));
    std::printf("eps_n %.1f: separation speed %.4f, contact %.4f s (linear model %.4f s)\n", en, u, t_out - t_in, tc);
    EXPECT_NEAR(u, en, 0.03);
    EXPECT_NEAR(t_out - t_in, tc, 0.1 * tc);
    // The energy budget: the dashpot's work (counted in the kicks) is the
    // dissipated energy, so E + D stays at E0 while (1 - eps²) of E0 (0.36 to
    // 0.96) is lost; what is left is the integrator's error at 20 steps per
    // contact (2e-4 undamped, 2.5e-3 to 5.2e-3 damped, measured; it falls as
    // dt², see DissipatedEnergyClosesTheBudgetAtSecondOrder), far below a
    // missing or double-counted loss.
    const double budget = std::abs(sys.totals().energy() + sys.dissipated() - E0) / E0;
    std::printf("eps_n %.1f: loss %.4f of E0, |E + D - E0|/E0 = %.2e\n", en, 1 - sys.totals().energy() / E0, budget);
    EXPECT_LT(budget, 7.8e-3);  // 1.5 times the largest measure (5.19e-3 at eps_n = 0.2)
    if (en == 1.0) {
      EXPECT_EQ(sys.dissipated(), 0.0);
    }
  }
}

TEST(Soft, DissipatedEnergyClosesTheBudgetAtSecondOrder) {
  // With the dashpot's work counted in the kicks, what E + D still misses is
  // the leapfrog's own error: it falls as dt² (halving the step divides it by
  // about 4), while a missing or double-counted loss would not shrink at all.
  const double k = 1e4 / 2, mu = 0.5, tc = M_PI / std::sqrt(k / mu);
  double err[2];
  for (int r = 0; r < 2; ++r) {
    Settings s = soft(1e4, 0.2);
    s.dt = tc / (20.0 * (r + 1));
    System sys(head_on(1.0), s);
    const double E0 = sys.totals().energy();
    while (sys.time() < 3.0) sys.step(1e30);
    err[r] = std::abs(sys.totals().energy() + sys.dissipated() - E0) / E0;
    EXPECT_GT(sys.dissipated(), 0.9 * E0);  // eps_n = 0.2: 96 % of E0 is lost
  }
  std::printf("|E + D - E0|/E0: %.2e at tc/20, %.2e at tc/40 (ratio %.1f)\n", err[0], err[1], err[0] / err[1]);
  EXPECT_GT(err[0] / err[1], 3.0);
  EXPECT_LT(err[1], 2.2e-3);  // measured 1.44e-3
}

TEST(Soft, ElasticContactConservesEnergyAndMomentum) {
  Settings s = soft(1e4, 1.0);
  System sys(head_on(1.0), s);
  const Totals t0 = sys.totals();
  double worst = 0;
  while (sys.time() < 3.0) {
    sys.step(1e30);
    worst = std::max(worst, std::abs(sys.totals().energy() / t0.energy() - 1));  // includes the spring energy
  }
  const double end = std::abs(sys.totals().energy() / t0.energy() - 1);
  std::printf("elastic contact: largest |E/E0 - 1| during it %.3e, at the end %.3e\n", worst, end);
  // measured 5.26e-3 (the leapfrog's bounded error while the spring acts)
  // and 2.05e-4 after the contact; bounds 1.5 times those
  EXPECT_LT(worst, 7.9e-3);
  EXPECT_NEAR(sys.totals().momentum[0], 0.0, 1e-14);
  EXPECT_LT(end, 3.1e-4);
}

TEST(Soft, SlidingContactObeysCoulombFriction) {
  // A sphere hitting a much heavier one while sliding tangentially: the
  // tangential impulse never exceeds mu_f times the normal impulse, and the
  // sliding sphere starts to spin. eps_n = 1, so the normal force never pulls
  // and the Coulomb bound holds for the impulses exactly.
  Bodies b;
  const double x1[3] = {0, 0, 0}, v1[3] = {0, 0, 0}, x2[3] = {2.0, 0, 0}, v2[3] = {-0.5, 3.0, 0};
  b.add(x1, v1, 1e6, 1.0, 0);
  b.add(x2, v2, 1.0, 1.0, 1);
  Settings s = soft(1e5, 1.0);
  std::get<SoftSphere>(s.collisions).friction = 0.3;
  System sys(std::move(b), s);
  const double E0 = sys.totals().energy();
  while (sys.time() < 1.0) sys.step(1e30);
  // Budget: without a dashpot, friction (the tangential spring cut back to
  // the Coulomb limit) is what dissipates.
  const double E = sys.totals().energy(), D = sys.dissipated();
  std::printf("sliding contact: friction dissipated %.4f of E0, |E + D - E0|/E0 = %.2e\n", D / E0,
              std::abs(E + D - E0) / E0);
  EXPECT_GT(D, 0.01 * E0);
  EXPECT_LT(std::abs(E + D - E0), 1.2e-4 * E0);  // measured 7.59e-5
  const double dvx = sys.bodies().v[3] - (-0.5), dvy = sys.bodies().v[4] - 3.0;
  EXPECT_GT(dvx, 0);                            // pushed back
  EXPECT_LT(dvy, 0);                            // slowed by friction
  EXPECT_LE(-dvy, 0.3 * dvx * (1 + 1e-9));      // Coulomb bound on the impulses
  EXPECT_GT(std::abs(sys.bodies().w[5]), 0.1);  // rolling starts
}

TEST(Soft, CohesiveSpringHoldsBelowItsStrainAndBreaksAbove) {
  // Two touching spheres joined by a cohesive spring (k = E pi r^2 / L0) fly
  // apart at speed u: the spring stretches by u / omega (omega = sqrt(k/mu));
  // below the maximum strain the pair stays bound, above it the spring breaks.
  for (double u : {0.5, 5.0}) {
    Bodies b;
    const double x1[3] = {0, 0, 0}, v1[3] = {-u / 2, 0, 0}, x2[3] = {2.0, 0, 0}, v2[3] = {u / 2, 0, 0};
    b.add(x1, v1, 1.0, 1.0, 0);
    b.add(x2, v2, 1.0, 1.0, 1);
    Settings s = soft(1e4, 0.5);
    CohesiveSprings springs;
    springs.youngs_modulus = 1e4;  // k = 1e4 pi / 2, omega = 177 1/s
    springs.max_strain = 0.01;     // stretch limit 0.02 m: breaks for u / omega > 0.02
    springs.damping = 0.0;
    std::get<SoftSphere>(s.collisions).cohesion = springs;
    System sys(std::move(b), s);
    ASSERT_EQ(sys.springs(), 1u);
    const double E0 = sys.totals().energy();
    while (sys.time() < 0.5) sys.step(1e30);
    const double gap = sys.bodies().x[3] - sys.bodies().x[0] - 2.0;
    // Budget: a broken spring's energy is dissipated.
    const double E = sys.totals().energy(), D = sys.dissipated();
    std::printf("u = %.1f: dissipated %.4f of E0, |E + D - E0|/E0 = %.2e\n", u, D / E0, std::abs(E + D - E0) / E0);
    // Breaking is a jump the leapfrog resolves to first order (the step keeps
    // a spring's stretch per step under eta_c of its breaking stretch): 4.75e-2
    // measured (3.64e-3 where the spring holds); uncounted, the spring's
    // energy would leave 0.49 of E0 open. Bounds 1.5 times the measures.
    EXPECT_LT(std::abs(E + D - E0), (u < 1 ? 5.5e-3 : 7.1e-2) * E0);
    if (u < 1) {
      EXPECT_EQ(sys.springs(), 1u);
      EXPECT_LT(std::abs(gap), 0.02 * 1.01);
    } else {
      EXPECT_EQ(sys.springs(), 0u);
      EXPECT_GT(gap, 1.0);
    }
  }
}

TEST(Soft, SelfGravitatingRubblePileSettles) {
  // Hard case: a pile of spheres (hcp with 2 % gaps, jittered) under its own
  // gravity with soft contacts and friction settles: it stays finite, loses
  // its kinetic energy, no body escapes, and the overlaps stay small (the
  // spring is stiff against the pile's weight).
  // 50 m pile of 5 m spheres: surface gravity 2e-5 m/s^2, so E = 1e5 Pa
  // keeps overlaps near 1e-3 of a radius; the 2 % gaps close in ~150 s.
  Bodies b = rubble_pile(50.0, 5.0, 2000.0, 0.5, 3);
  const std::size_t n = b.size();
  Settings s;
  SoftSphere contact;
  contact.youngs_modulus = 1e5;
  contact.restitution_normal = 0.3;
  contact.friction = 0.6;
  s.collisions = contact;
  System sys(std::move(b), s);
  const double E0 = sys.totals().energy();
  double peak_ke = 0;
  const double t_end = 1200;
  while (sys.time() < t_end) {
    sys.step(t_end - sys.time());
    peak_ke = std::max(peak_ke, sys.totals().kinetic);
  }
  const auto& bb = sys.bodies();
  ASSERT_EQ(bb.size(), n);
  double rmax = 0;
  for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, std::hypot(bb.x[3 * i], bb.x[3 * i + 1], bb.x[3 * i + 2]));
  std::size_t count = 0;
  aggregates(bb, -0.02, count);  // pairs overlapping by more than 2 % of the contact distance
  std::printf("%zu bodies, %lld steps, peak kinetic %.3e J, final %.3e J, outermost centre %.1f m\n", n,
              static_cast<long long>(sys.steps()), peak_ke, sys.totals().kinetic, rmax);
  const double budget = std::abs(sys.totals().energy() + sys.dissipated() - E0) / std::abs(E0);
  std::printf("pile: |E + D - E0|/|E0| = %.2e (dissipated %.3e J, E0 %.3e J)\n", budget, sys.dissipated(), E0);
  // dashpots and friction: 5.04e-4 measured; twice that (the pile's tree
  // gravity sums are compiled per instruction set and move between hosts)
  EXPECT_LT(budget, 1e-3);
  EXPECT_GT(n, 300u);
  EXPECT_LT(sys.totals().kinetic, 0.05 * peak_ke);
  EXPECT_LT(rmax, 50.0);
  EXPECT_EQ(count, n);
}

TEST(NbodyValidation, ColdCloudCollapsesIntoOneRubblePile) {
  // Reaccumulation without merging: a cold cloud of 300 spheres (5 m, filling
  // 2 % of a 110 m sphere) collapses under its gravity and, with soft contacts
  // and friction, settles into one rubble pile: one aggregate of bodies in
  // contact holding all the mass (within 1 %), at rest.
  Bodies b = uniform_cloud(300, 300 * 2000 * 4.0 / 3.0 * M_PI * 125, 110, 2000, 0.0, 0.0, 11);
  const double M = std::accumulate(b.m.begin(), b.m.end(), 0.0);
  Settings s;
  SoftSphere contact;
  contact.youngs_modulus = 1e5;
  contact.restitution_normal = 0.2;
  contact.friction = 0.6;
  s.collisions = contact;
  System sys(std::move(b), s);
  const double rho_mean = M / (4.0 / 3.0 * M_PI * 110 * 110 * 110);
  const double t_ff = std::sqrt(3 * M_PI / (32 * 6.6743e-11 * rho_mean)), t_end = 4 * t_ff;
  double peak = 0;
  while (sys.time() < t_end) {
    sys.step(t_end - sys.time());
    peak = std::max(peak, sys.totals().kinetic);
  }
  std::size_t count = 0;
  auto agg = aggregates(sys.bodies(), 0.05, count);
  double largest = 0;
  for (std::size_t i = 0; i < sys.bodies().size(); ++i)
    if (agg[i] == 0) largest += sys.bodies().m[i];
  std::printf("%lld steps to 4 t_ff (%.0f s): %zu aggregates, the largest %.4f of the mass; kinetic %.2e of its peak\n",
              static_cast<long long>(sys.steps()), t_end, count, largest / M, sys.totals().kinetic / peak);
  EXPECT_GT(largest / M, 0.99);
  EXPECT_LT(sys.totals().kinetic, 0.01 * peak);
}
