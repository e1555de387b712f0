// SPDX-License-Identifier: GPL-3.0-or-later
// Block time steps (hierarchical kick-drift-kick): each body at its own
// power-of-two step. References: the leapfrog's bounded energy error on each
// Kepler orbit (as in test_dynamics.cpp), the Plummer sphere's virial
// equilibrium, and conservation of mass, momentum and energy + dissipation
// through mergers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rubble/nbody/nbody.hpp"

using namespace rubble;
using namespace rubble::nbody;

namespace {
// The internal energy of the pair (b0, b0 + 1): kinetic in its centre-of-mass
// frame plus the mutual potential (G = 1, point masses).
double pair_energy(const Bodies& b, std::size_t k) {
  const std::size_t i = k, j = k + 1;
  const double M = b.m[i] + b.m[j], mu = b.m[i] * b.m[j] / M;
  double v2 = 0, r2 = 0;
  for (int c = 0; c < 3; ++c) {
    v2 += std::pow(b.v[3 * j + c] - b.v[3 * i + c], 2);
    r2 += std::pow(b.x[3 * j + c] - b.x[3 * i + c], 2);
  }
  return 0.5 * mu * v2 - b.m[i] * b.m[j] / std::sqrt(r2);
}

struct Binaries {
  double err_a = 0, err_b = 0, first_b = 0;  // largest |dE/E| of each binary (B: also over its first orbit)
  std::uint64_t evaluations = 0;
  std::int64_t steps = 0;
};

// Two Kepler binaries (masses 0.6 + 0.4, e = 0.5) 1e4 apart: A with a = 1,
// B with a = 16 (a period 64 times longer). Body radii scale with a, so both
// step criteria (density and acceleration) scale with the orbit: B's bodies
// may step 64 times longer than A's. Followed for 8 orbits of B.
Binaries two_binaries(int block_levels) {
  Bodies a = kepler_pair(0.6, 0.4, 0.2, 0.2, 1.0, 0.5, 1.0);
  Bodies b = kepler_pair(0.6, 0.4, 3.2, 3.2, 16.0, 0.5, 1.0);
  for (std::size_t i = 0; i < 2; ++i) {
    const double x[3] = {b.x[3 * i] + 1e4, b.x[3 * i + 1], b.x[3 * i + 2]};
    a.add(x, &b.v[3 * i], b.m[i], b.r[i], static_cast<std::int64_t>(2 + i));
  }
  Settings s;
  s.gravity = GravityMethod::direct;
  s.tree.G = 1.0;
  s.softening_length = 0;
  s.collisions = NoCollisions{};
  s.block_levels = block_levels;
  System sys(std::move(a), s);
  const double Ea = pair_energy(sys.bodies(), 0), Eb = pair_energy(sys.bodies(), 2);
  const double P_b = 2 * M_PI * std::pow(16.0, 1.5);
  Binaries r;
  while (sys.time() < 8 * P_b) {
    sys.step(8 * P_b - sys.time());
    r.err_a = std::max(r.err_a, std::abs(pair_energy(sys.bodies(), 0) / Ea - 1));
    const double eb = std::abs(pair_energy(sys.bodies(), 2) / Eb - 1);
    r.err_b = std::max(r.err_b, eb);
    if (sys.time() <= P_b) r.first_b = std::max(r.first_b, eb);
  }
  r.evaluations = sys.force_evaluations();
  r.steps = sys.steps();
  return r;
}
}  // namespace

// With one global step both binaries take A's step; with block steps B's
// bodies take steps 64 times longer (6 levels). The two binaries are the
// same orbit at two scales, and every level's step is a power of two, so at
// their own steps they must integrate alike: B's energy error equals A's
// (within 5 %; a wrong kick where a body changes level would tell them
// apart), both within 2e-4 (the global run's A: 1.37e-4) and not growing over
// B's 8 orbits. Force evaluations: at most 0.75 of the global run's. (Not
// (2 + 2/64)/4 = 0.51: A's steps, powers of two below its criterion, are on
// average 0.73 of the global run's adaptive step.)
TEST(BlockSteps, TwoBinariesEachKeepTheirOwnStep) {
  const Binaries global = two_binaries(0), block = two_binaries(8);
  const double ratio = static_cast<double>(block.evaluations) / static_cast<double>(global.evaluations);
  std::printf("global: %lld steps, %llu force evaluations, |dE/E| A %.2e B %.2e\n",
              static_cast<long long>(global.steps), static_cast<unsigned long long>(global.evaluations), global.err_a,
              global.err_b);
  std::printf("block:  %lld steps, %llu force evaluations (%.3f of global), |dE/E| A %.2e B %.2e (first orbit %.2e)\n",
              static_cast<long long>(block.steps), static_cast<unsigned long long>(block.evaluations), ratio,
              block.err_a, block.err_b, block.first_b);
  EXPECT_LT(ratio, 0.75);
  EXPECT_LT(block.err_a, 2e-4);
  EXPECT_NEAR(block.err_b / block.err_a, 1.0, 0.05);
  EXPECT_LT(block.err_b, 1.5 * block.first_b + 1e-12) << "B's energy error grows";
}

// A Plummer (1911) sphere of 2000 bodies (G = M = a = 1, Plummer softening
// 0.01, body radius 0.05) over 5 crossing times, both ways: the virial ratio
// within 5 % of 1, momentum to 1e-3 of sqrt(2 T0) (tree forces are not
// pairwise symmetric). With block steps each body takes its own step instead
// of the smallest one: the energy error is larger (measured 2.37e-4 against
// 5.29e-5) for at most 0.7 of the force evaluations (measured 0.56).
// Momentum: measured 2.8e-5 (block) and 2.2e-5 (global). The energy and
// momentum bounds are twice the measures, not 1.5 times: the tree's sums are
// compiled per instruction set, and the same runs move by up to 45 % between
// an AVX2 and an AVX-512 host (the Plummer virial ratio: 0.6 % and 0.87 %).
TEST(BlockSteps, PlummerSphereStaysInEquilibriumWithFewerForces) {
  const double G = 1.0, rv = 16.0 / (3 * M_PI), t_cr = std::sqrt(rv * rv * rv / G);
  double err[2] = {0, 0};
  std::uint64_t evals[2] = {0, 0};
  for (int mode = 0; mode < 2; ++mode) {
    const double m = 1.0 / 2000, r = 0.05, rho = m / (4.0 / 3.0 * M_PI * r * r * r);
    Bodies b = plummer_sphere(2000, 1.0, 1.0, rho, G, 5);
    Settings s;
    s.tree.G = G;
    s.tree.softening = octree::Softening::plummer;
    s.softening_length = 0.01;
    s.collisions = NoCollisions{};
    s.block_levels = mode == 1 ? 6 : 0;
    System sys(std::move(b), s);
    const Totals t0 = sys.totals();
    double worst_q = 0;
    while (sys.time() < 5 * t_cr) {
      sys.step(5 * t_cr - sys.time());
      const Totals t = sys.totals();
      worst_q = std::max(worst_q, std::abs(2 * t.kinetic / std::abs(t.potential) - 1));
    }
    const Totals t = sys.totals();
    err[mode] = std::abs(t.energy() / t0.energy() - 1);
    evals[mode] = sys.force_evaluations();
    double dp = 0;
    for (int k = 0; k < 3; ++k) dp += std::pow(t.momentum[k] - t0.momentum[k], 2);
    std::printf("%s: %lld steps, %llu force evaluations, |dE/E| %.2e, max |2T/|W| - 1| %.3f, momentum %.1e\n",
                mode ? "block " : "global", static_cast<long long>(sys.steps()),
                static_cast<unsigned long long>(evals[mode]), err[mode], worst_q,
                std::sqrt(dp) / std::sqrt(2 * t0.kinetic));
    EXPECT_LT(worst_q, 0.05);
    EXPECT_LT(std::sqrt(dp) / std::sqrt(2 * t0.kinetic), 5.6e-5);
  }
  EXPECT_LT(err[1], 4.7e-4);
  EXPECT_LT(static_cast<double>(evals[1]), 0.7 * static_cast<double>(evals[0]));
}

// A cold uniform cloud of 1000 spheres reaccumulates with perfect merging
// and block steps (as Dynamics.ColdCloudReaccumulatesIntoOneBody does with
// one step): one body holding the cloud's mass (exactly), E + dissipated
// conserved to 3.4e-4 (measured 1.7e-4; twice, for the tree's per-ISA sums
// as in the test above), angular momentum to 1e-3 (measured 5.3e-4).
TEST(BlockSteps, ColdCloudReaccumulatesThroughMergers) {
  Bodies b = uniform_cloud(1000, 6.7e10, 500, 2000, 0.0, 2e-5, 4);
  Settings s;
  s.collisions = Merge{};
  s.block_levels = 6;
  System sys(std::move(b), s);
  const Totals t0 = sys.totals();
  while (sys.time() < 5 * 3600 && sys.bodies().size() > 1) sys.step(5 * 3600 - sys.time());
  ASSERT_EQ(sys.bodies().size(), 1u);
  const Totals t = sys.totals();
  EXPECT_NEAR(t.mass, t0.mass, 1e-14 * t0.mass);
  double dL = 0, L = 0;
  for (int k = 0; k < 3; ++k)
    dL += std::pow(t.angular_momentum[k] - t0.angular_momentum[k], 2), L += std::pow(t0.angular_momentum[k], 2);
  std::printf("cold cloud, block steps: %lld steps, %llu force evaluations, dL/L %.1e, d(E + D)/E0 %.1e\n",
              static_cast<long long>(sys.steps()), static_cast<unsigned long long>(sys.force_evaluations()),
              std::sqrt(dL / L), (t.energy() + sys.dissipated()) / t0.energy() - 1);
  EXPECT_LT(std::sqrt(dL / L), 1e-3);
  EXPECT_NEAR(t.energy() + sys.dissipated(), t0.energy(), 3.4e-4 * std::abs(t0.energy()));
}

namespace {
struct Flyby {
  double impulse = 0, momentum_error = 0, global_impulse = 0;
  std::size_t woken = 0;
};
// A small fast body B flies past a large one A at rest (equal densities, G =
// 1, point masses, no collisions): radius 0.1 and 1e-6, impact parameter 0.2,
// speed 1000, from x = -2 to +2. Near A, B's acceleration puts it about eight
// levels finer than A, whose own step (its density's, 1.9e-3) is ten times
// the passage time b / v. Returns B's momentum change (the impulse A should
// receive back) and the total momentum's change, for block steps with the
// limiter on or off, and B's momentum change with one global step.
Flyby flyby(bool limiter) {
  Flyby out;
  for (int block = 0; block < 2; ++block) {
    Bodies b;
    const double rho = 1.0 / (4.0 / 3.0 * M_PI * 1e-3);  // A: mass 1, radius 0.1
    const double xa[3] = {0, 0, 0}, va[3] = {0, 0, 0}, xb[3] = {-2, 0.2, 0}, vb[3] = {1000, 0, 0};
    b.add(xa, va, 1.0, 0.1, 0);
    b.add(xb, vb, rho * 4.0 / 3.0 * M_PI * 1e-18, 1e-6, 1);
    Settings s;
    s.gravity = GravityMethod::direct;
    s.tree.G = 1.0;
    s.softening_length = 0;
    s.collisions = NoCollisions{};
    s.block_levels = block ? 10 : 0;
    s.block_limiter = limiter;
    System sys(std::move(b), s);
    const double t_end = 4.0 / 1000;
    double p0[3], p1[3];
    auto momentum = [&](double* p) {
      const Bodies& q = sys.bodies();
      for (int c = 0; c < 3; ++c) p[c] = q.m[0] * q.v[c] + q.m[1] * q.v[3 + c];
    };
    momentum(p0);
    while (sys.time() < t_end) out.woken += sys.step(t_end - sys.time()).woken;
    momentum(p1);
    const Bodies& q = sys.bodies();
    const double J = q.m[1] * std::hypot(q.v[3] - 1000, q.v[4], q.v[5]);
    if (block) {
      out.impulse = J;
      out.momentum_error = std::hypot(p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]);
    } else {
      out.global_impulse = J;
    }
  }
  return out;
}
}  // namespace

// Saitoh & Makino (2009): without the limiter the large body, on a step
// longer than the passage, misses most of the impulse the small one gives it,
// and momentum is lost; woken to within two levels of the small body's, it
// receives the impulse back. Reference: momentum conservation (exact for the
// pairwise-symmetric direct forces of a global step) and the global step's
// deflection.
TEST(BlockSteps, TheLimiterWakesASlowBodyForAFastFlyby) {
  const Flyby on = flyby(true), off = flyby(false);
  std::printf("flyby: impulse %.4e (global step %.4e); momentum lost: limiter on %.3f, off %.3f of it; %zu woken\n",
              on.impulse, on.global_impulse, on.momentum_error / on.impulse, off.momentum_error / off.impulse,
              on.woken);
  EXPECT_GT(on.woken, 0u);
  EXPECT_LE(on.woken, 3u);  // a woken body reopens within the gap (at its own level it is woken again and again: 18)
  EXPECT_EQ(off.woken, 0u);
  EXPECT_NEAR(on.impulse, on.global_impulse, 0.02 * on.global_impulse);
  EXPECT_LT(on.momentum_error, 0.05 * on.impulse);
  EXPECT_GT(off.momentum_error, 0.3 * off.impulse);  // the case is hard enough to need the limiter
}

TEST(BlockSteps, SoftContactsAndFixedStepsAreRefused) {
  Settings s;
  SoftSphere contact;
  contact.youngs_modulus = 1e7;
  s.collisions = contact;
  s.block_levels = 4;
  EXPECT_THROW(System(uniform_cloud(10, 1e6, 50, 2000, 0, 0, 1), s), InputError);
  s.collisions = Merge{};
  s.dt = 1.0;
  EXPECT_THROW(System(uniform_cloud(10, 1e6, 50, 2000, 0, 0, 1), s), InputError);
}
