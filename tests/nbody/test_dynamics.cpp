// SPDX-License-Identifier: GPL-3.0-or-later
// N-body dynamics against exact or published results: Kepler orbits (period
// and bounded, non-drifting leapfrog energy error), a Plummer sphere in virial
// equilibrium, cold collapses that reaccumulate into one body, and the hard
// case of a dense cold collapse of 1e4 bouncing spheres.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rubble/nbody/nbody.hpp"

using namespace rubble;
using namespace rubble::nbody;

namespace {
double relative_momentum(const Totals& a, const Totals& b, double scale) {
  double d = 0;
  for (int k = 0; k < 3; ++k) d += (a.momentum[k] - b.momentum[k]) * (a.momentum[k] - b.momentum[k]);
  return std::sqrt(d) / scale;
}

// Kepler (1609): a two-body orbit of period 2π sqrt(a³/(G M)), followed with
// the fixed-step leapfrog, which is symplectic: its energy error oscillates
// with the orbit and does not grow. The period is measured from the angle the
// relative position sweeps (unwrapped) for the circular orbit, and between the
// first and last pericentre passages (radial period) for the eccentric one.
// Returns the relative period error.
double kepler(double e, int steps_per_orbit, double energy_bound) {
  const double G = 1.0, a = 1.0, P = 2 * M_PI;  // M = 1
  Bodies b = kepler_pair(0.6, 0.4, 1e-3, 1e-3, a, e, G);
  Settings s;
  s.gravity = GravityMethod::direct;
  s.tree.G = G;
  s.softening_length = 0;
  s.collisions = NoCollisions{};
  s.dt = P / steps_per_orbit;
  System sys(std::move(b), s);
  const double E0 = sys.totals().energy();
  double first = 0, last = 0, angle = 0, prev = 0, r1 = 0, r2 = 0, t_first = -1, t_last = 0;
  int pericentres = 0;
  const int orbits = 1000;
  for (int o = 0; o < orbits; ++o) {
    double worst = 0;
    for (int k = 0; k < steps_per_orbit; ++k) {
      sys.step(1e30);
      worst = std::max(worst, std::abs(sys.totals().energy() / E0 - 1));
      const auto& x = sys.bodies().x;
      const double now = std::atan2(x[4] - x[1], x[3] - x[0]);
      double d = now - prev;
      if (d < -M_PI) d += 2 * M_PI;
      if (d > M_PI) d -= 2 * M_PI;
      angle += d;
      prev = now;
      const double r = std::hypot(x[3] - x[0], x[4] - x[1], x[5] - x[2]);
      if (k + o > 1 && r2 > r1 && r > r1) {  // r1 was a minimum: vertex of the parabola through the three
        const double tm = sys.time() - s.dt + s.dt * 0.5 * (r2 - r) / (r2 - 2 * r1 + r);
        if (t_first < 0) t_first = tm;
        t_last = tm;
        ++pericentres;
      }
      r2 = r1;
      r1 = r;
    }
    if (o < 10) first = std::max(first, worst);
    if (o >= orbits - 10) last = std::max(last, worst);
  }
  const double period = e == 0 ? 2 * M_PI * sys.time() / angle : (t_last - t_first) / (pericentres - 1);
  std::printf(
      "e = %.1f, %d steps per orbit: max |dE/E| over the first 10 orbits %.2e, the last 10 %.2e; period %.8f "
      "(exact %.8f, relative error %.1e)\n",
      e, steps_per_orbit, first, last, period, P, period / P - 1);
  EXPECT_LT(last, energy_bound);
  EXPECT_LT(last, 1.5 * first + 1e-12) << "energy error grows";
  if (e > 0) {  // the detector saw (nearly) every passage
    EXPECT_GT(pericentres, 0.95 * orbits);
  }
  return period / P - 1;
}
}  // namespace

// The leapfrog's energy and period errors are O(dt²): the period error is
// below (ω dt)² (twice that at the pericentre of e = 0.9, where the orbit's
// mean energy offset lengthens the radial period) and falls by 4 (±15 %)
// when the step is halved.
TEST(Dynamics, KeplerCircularOrbitFor1000Orbits) {
  // energy: measured 2.43e-7 and 1.52e-8 (the leapfrog's bounded error;
  // fourth order in dt on a circle), bounds 1.5 times those
  const double w_dt = 2 * M_PI / 200;
  const double e1 = kepler(0.0, 200, 3.6e-7), e2 = kepler(0.0, 400, 2.3e-8);
  EXPECT_LT(std::abs(e1), w_dt * w_dt);
  EXPECT_NEAR(e1 / e2, 4.0, 0.6);
}
TEST(Dynamics, KeplerEccentricOrbitFor1000Orbits) {
  // at pericentre the orbit turns fastest: ω_p dt = v_p dt / r_p with
  // v_p/r_p = sqrt(G M (1 + e)/(a (1 - e))) / (a (1 - e)) = 43.6 for e = 0.9
  const double wp_dt = 43.6 * 2 * M_PI / 2000;
  const double e1 = kepler(0.9, 2000, 4e-2), e2 = kepler(0.9, 4000, 1e-2);
  EXPECT_LT(std::abs(e1), 2 * wp_dt * wp_dt);
  EXPECT_NEAR(e1 / e2, 4.0, 0.6);
}

TEST(Dynamics, PlummerSphereStaysInVirialEquilibrium) {
  // Plummer (1911) sphere, N = 1e4, G = M = a = 1, virial radius
  // r_v = 16 a/(3π): the virial ratio 2T/|W| stays near 1 for ten crossing
  // times t_cr = sqrt(r_v³/(G M)) (Hénon units: t_cr = 2 sqrt(2) in those).
  const std::size_t n = 10000;
  const double G = 1.0, rv = 16.0 / (3 * M_PI), t_cr = std::sqrt(rv * rv * rv / G);
  Bodies b = plummer_sphere(n, 1.0, 1.0, 1e12, G, 3);
  Settings s;
  s.tree.G = G;
  s.tree.softening = octree::Softening::plummer;
  s.softening_length = 0.01;
  s.collisions = NoCollisions{};
  s.dt = t_cr / 100;
  System sys(std::move(b), s);
  const Totals t0 = sys.totals();
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    sys.step(1e30);
    if (k % 100 == 99) {
      const Totals t = sys.totals();
      const double q = 2 * t.kinetic / std::abs(t.potential);
      worst = std::max(worst, std::abs(q - 1));
      std::printf("t = %5.1f t_cr: 2T/|W| = %.4f, dE/E = %.2e\n", sys.time() / t_cr, q, t.energy() / t0.energy() - 1);
    }
  }
  const Totals t = sys.totals();
  // Measured: the virial ratio within 0.6 % of 1 on an AVX2 host and 0.87 %
  // on an AVX-512 one (the tree's sums are compiled for each instruction
  // set and chosen at run time, so the orbits differ), as expected from the
  // N^-1/2 = 1 % fluctuations of 2T/|W| at N = 1e4; the energy at the end
  // 4.5e-4 and 2.75e-4. Bounds 1.5 times the larger.
  EXPECT_LT(worst, 1.3e-2);
  EXPECT_LT(std::abs(t.energy() / t0.energy() - 1), 6.8e-4);
  EXPECT_LT(relative_momentum(t, t0, std::sqrt(2 * t0.kinetic)), 1e-3);  // tree forces are not pairwise symmetric
}

TEST(Dynamics, ColdCloudReaccumulatesIntoOneBody) {
  // A cold uniform cloud of 1000 spheres (mean density 128 kg/m^3, free-fall
  // time 1.6 h) with perfect merging ends as one body holding the cloud's
  // mass, momentum and angular momentum; E + dissipated is conserved.
  Bodies b = uniform_cloud(1000, 6.7e10, 500, 2000, 0.0, 2e-5, 4);
  Settings s;
  s.collisions = Merge{};
  System sys(std::move(b), s);
  const Totals t0 = sys.totals();
  while (sys.time() < 5 * 3600 && sys.bodies().size() > 1) sys.step(5 * 3600 - sys.time());
  ASSERT_EQ(sys.bodies().size(), 1u);
  const Totals t = sys.totals();
  EXPECT_NEAR(t.mass, t0.mass, 1e-14 * t0.mass);
  double dL = 0, L = 0;
  for (int k = 0; k < 3; ++k)
    dL += std::pow(t.angular_momentum[k] - t0.angular_momentum[k], 2), L += std::pow(t0.angular_momentum[k], 2);
  std::printf("cold cloud, one step: %lld steps, dL/L %.2e, d(E + D)/E0 %.2e\n", static_cast<long long>(sys.steps()),
              std::sqrt(dL / L), (t.energy() + sys.dissipated()) / t0.energy() - 1);
  // measured dL/L 1.24e-4 and 2.00e-5; bounds twice those (the tree's sums
  // are compiled per instruction set and move between hosts: BlockSteps)
  EXPECT_LT(std::sqrt(dL / L), 2.5e-4);  // tree forces: not exact; merges: exact
  EXPECT_NEAR(t.energy() + sys.dissipated(), t0.energy(), 4e-5 * std::abs(t0.energy()));
  EXPECT_GT(std::abs(sys.bodies().w[2]), 0);  // the cloud's rotation became the body's spin
}

TEST(Dynamics, DenseColdCollapseOfBouncingSpheresStaysStable) {
  // Hard case: 1e4 spheres (filling factor 1.2 %), at rest, collapse to the
  // moment of deepest collapse and bounce (eps_n = 0.5), merging below the
  // mutual escape speed (pkdgrav's practice against inelastic collapse; in a
  // cold collapse nearly every contact is that slow, and a merged body that
  // grows into its neighbours merges with them once they approach). Checks:
  // finite, momentum kept, E + dissipated conserved, one body fewer per
  // merger at every step. (Overlaps are allowed: a merged body grows into
  // neighbours that are not approaching.)
  Bodies b = uniform_cloud(10000, 1e12, 1000, 2000, 0.0, 0.0, 8);
  Settings s;
  Bounce bounce;
  bounce.restitution_normal = 0.5;
  bounce.merge_speed_factor = 1.0;
  s.collisions = bounce;
  System sys(std::move(b), s);
  const Totals t0 = sys.totals();
  std::size_t collisions = 0, merges = 0;
  const double t_ff = std::sqrt(3 * M_PI / (32 * 6.6743e-11 * 1e12 / (4.0 / 3.0 * M_PI * 1e9)));
  // every merger removes exactly one body (no pair resolved twice, no stale
  // partner): checked step by step
  std::size_t before = sys.bodies().size();
  while (sys.time() < t_ff) {  // to the moment of deepest collapse
    auto r = sys.step(t_ff - sys.time());
    collisions += r.collisions;
    merges += r.merges;
    EXPECT_EQ(before - sys.bodies().size(), r.merges) << "step " << sys.steps();  // one body fewer per merger
    before = sys.bodies().size();
  }
  const Totals t = sys.totals();
  std::printf("%lld steps, %zu collisions, %zu merges, %zu bodies left; (E + dissipated)/E0 - 1 = %.2e\n",
              static_cast<long long>(sys.steps()), collisions, merges, sys.bodies().size(),
              (t.energy() + sys.dissipated()) / t0.energy() - 1);
  EXPECT_GT(collisions, 5000u);
  // measured -3.75e-4; twice that (per-instruction-set tree sums, as above)
  EXPECT_NEAR(t.energy() + sys.dissipated(), t0.energy(), 7.5e-4 * std::abs(t0.energy()));
  EXPECT_LT(relative_momentum(t, t0, t.mass * std::sqrt(2 * std::abs(t0.energy()) / t0.mass)), 1e-3);
}

TEST(Dynamics, RelativeOpeningCriterionTracksDirectSummation) {
  // The GADGET-2 criterion against the last step's accelerations (the first
  // evaluation uses the angle): a Plummer sphere (N = 2000) over one crossing
  // time ends with the energy and virial ratio of the direct-summation run.
  const double G = 1.0, rv = 16.0 / (3 * M_PI), t_cr = std::sqrt(rv * rv * rv / G);
  const Bodies ic = plummer_sphere(2000, 1.0, 1.0, 1e12, G, 7);
  auto follow = [&](GravityMethod method, octree::Opening opening) {
    Settings s;
    s.gravity = method;
    s.tree.G = G;
    s.tree.opening = opening;
    s.tree.relative_tolerance = 1e-3;
    s.tree.softening = octree::Softening::plummer;
    s.softening_length = 0.01;
    s.collisions = NoCollisions{};
    s.dt = t_cr / 50;
    System sys(Bodies(ic), s);
    for (int k = 0; k < 50; ++k) sys.step(1e30);
    return sys.totals();
  };
  const Totals d = follow(GravityMethod::direct, octree::Opening::angle);
  const Totals r = follow(GravityMethod::tree, octree::Opening::relative);
  std::printf("after one crossing time: E direct %.6f, tree (relative, alpha 1e-3) %.6f; 2T/|W| %.4f and %.4f\n",
              d.energy(), r.energy(), 2 * d.kinetic / std::abs(d.potential), 2 * r.kinetic / std::abs(r.potential));
  EXPECT_NEAR(r.energy(), d.energy(), 1e-3 * std::abs(d.energy()));
  EXPECT_NEAR(2 * r.kinetic / std::abs(r.potential), 2 * d.kinetic / std::abs(d.potential), 5e-3);
}
