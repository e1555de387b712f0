// SPDX-License-Identifier: GPL-3.0-or-later
// Collision prediction and resolution: exact conservation laws for merging
// and bouncing, the restitution rules (Richardson 1994 / pkdgrav), and the
// event-driven drift on hard cases (overlaps, piles of simultaneous contacts,
// hypervelocity crossings inside one step).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>

#include <Eigen/Dense>
#include <cmath>

#include "rubble/nbody/nbody.hpp"

using namespace rubble;
using namespace rubble::nbody;
using Vec = Eigen::Vector3d;

namespace {
Vec at(const std::vector<double>& a, std::size_t i) { return Vec(a[3 * i], a[3 * i + 1], a[3 * i + 2]); }

struct Budget {
  Vec p, L;
  double m, ke;
};
Budget budget(const Bodies& b) {
  Budget t{Vec::Zero(), Vec::Zero(), 0, 0};
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double I = inertia_factor * b.m[i] * b.r[i] * b.r[i];
    t.m += b.m[i];
    t.p += b.m[i] * at(b.v, i);
    t.L += at(b.x, i).cross(b.m[i] * at(b.v, i)) + I * at(b.w, i);
    t.ke += 0.5 * b.m[i] * at(b.v, i).squaredNorm() + 0.5 * I * at(b.w, i).squaredNorm();
  }
  return t;
}

Bodies pair(const Vec& x1, const Vec& v1, const Vec& w1, double m1, double r1, const Vec& x2, const Vec& v2,
            const Vec& w2, double m2, double r2) {
  Bodies b;
  b.add(x1.data(), v1.data(), m1, r1, 1);
  b.add(x2.data(), v2.data(), m2, r2, 2);
  for (int d = 0; d < 3; ++d) b.w[d] = w1[d], b.w[3 + d] = w2[d];
  return b;
}

Bounce bouncing(double eps_n, double eps_t = 1.0) {
  Bounce m;
  m.restitution_normal = eps_n;
  m.restitution_tangential = eps_t;
  return m;
}

Settings no_gravity(Collisions model) {
  Settings s;
  s.gravity = GravityMethod::none;
  s.collisions = model;
  return s;
}
}  // namespace

TEST(Collisions, ContactTimeOfStraightLines) {
  // two unit spheres 10 apart closing at 2: touch when the gap of 8 is closed, t = 4
  const double d[3] = {10, 0, 0}, u[3] = {-2, 0, 0};
  EXPECT_NEAR(contact_time(d, u, 2.0, 10.0, false), 4.0, 1e-14);
  EXPECT_LT(contact_time(d, u, 2.0, 3.9, false), 0);  // beyond the horizon
  const double away[3] = {2, 0, 0};
  EXPECT_LT(contact_time(d, away, 2.0, 100.0, false), 0);
  // a miss: impact parameter 3 > R = 2
  const double off[3] = {10, 3, 0};
  EXPECT_LT(contact_time(off, u, 2.0, 100.0, false), 0);
  // grazing at impact parameter 1.5: t = (10 - sqrt(4 - 2.25)) / 2
  const double graze[3] = {10, 1.5, 0};
  EXPECT_NEAR(contact_time(graze, u, 2.0, 100.0, false), (10 - std::sqrt(4 - 2.25)) / 2, 1e-13);
  // overlapping: now if approaching (or if overlaps count), never if separating
  const double ov[3] = {1, 0, 0};
  EXPECT_EQ(contact_time(ov, u, 2.0, 1.0, false), 0.0);
  EXPECT_LT(contact_time(ov, away, 2.0, 1.0, false), 0);
  EXPECT_EQ(contact_time(ov, away, 2.0, 1.0, true), 0.0);
  // hypervelocity: 1e4 m/s closing, 1 m spheres 100 m apart, step 1 s
  const double d2[3] = {100, 0.5, 0}, u2[3] = {-1e4, 0, 0};
  EXPECT_NEAR(contact_time(d2, u2, 2.0, 1.0, false), (100 - std::sqrt(4 - 0.25)) / 1e4, 1e-15);
}

TEST(Collisions, MergingConservesMassMomentumAndAngularMomentum) {
  Bodies b = pair(Vec(0, 0, 0), Vec(1, 2, -0.5), Vec(0.1, -0.3, 0.2), 3.0, 1.0, Vec(1.9, 0.4, -0.2), Vec(-2, 0.5, 1),
                  Vec(-0.4, 0.0, 0.9), 1.5, 0.8);
  b.damage = {0.2, 1.0};
  const Budget before = budget(b);
  const double lost = merge(b, 0, 1);
  std::vector<char> dead = {0, 1};
  b.remove(dead);
  const Budget after = budget(b);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(after.m, before.m, 1e-15 * before.m);
  EXPECT_LT((after.p - before.p).norm(), 1e-14 * before.p.norm());
  EXPECT_LT((after.L - before.L).norm(), 1e-14 * before.L.norm());
  EXPECT_NEAR(lost, before.ke - after.ke, 1e-13 * before.ke);
  EXPECT_GT(lost, 0);
  EXPECT_NEAR(b.r[0], std::cbrt(1.0 + 0.512), 1e-15);  // volume conserved
  EXPECT_NEAR(b.damage[0], (3.0 * 0.2 + 1.5 * 1.0) / 4.5, 1e-15);
  EXPECT_EQ(b.id[0], 1);  // the heavier body's id
}

TEST(Collisions, HeadOnBounceReboundsWithTheNormalRestitution) {
  for (double en : {1.0, 0.8, 0.3, 0.0}) {
    Bodies b =
        pair(Vec(0, 0, 0), Vec(1, 0, 0), Vec::Zero(), 2.0, 1.0, Vec(2, 0, 0), Vec(-3, 0, 0), Vec::Zero(), 1.0, 1.0);
    const Budget before = budget(b);
    const double lost = bounce(b, 0, 1, en, 1.0);
    const Budget after = budget(b);
    const double u_after = b.v[3] - b.v[0];
    EXPECT_NEAR(u_after, en * 4.0, 1e-14) << "en = " << en;  // impact speed 4 -> separation speed en * 4
    EXPECT_LT((after.p - before.p).norm(), 1e-14);
    EXPECT_LT((after.L - before.L).norm(), 1e-14);
    // kinetic energy lost: (1 - en^2) mu u^2 / 2 with mu = 2/3
    EXPECT_NEAR(lost, 0.5 * (1 - en * en) * (2.0 / 3.0) * 16, 1e-13);
    EXPECT_NEAR(b.w[0] + b.w[1] + b.w[2] + b.w[3] + b.w[4] + b.w[5], 0.0, 1e-15);  // no spin from a head-on hit
  }
}

TEST(Collisions, ObliqueBounceChangesSpinsAsTheModelSays) {
  // Sphere 2 grazes sphere 1 (both at rest spin-free) with a tangential
  // contact velocity. The contact point's tangential velocity after the
  // bounce is eps_t times the one before (Richardson 1994), normal eps_n, and
  // the spins are those of the tangential impulse's torque.
  const double m1 = 2.0, m2 = 1.0, r1 = 1.0, r2 = 0.5;
  const Vec n = Vec(1, 1, 0).normalized();
  for (double et : {1.0, 0.5, 0.0, -0.5}) {
    Bodies b =
        pair(Vec::Zero(), Vec::Zero(), Vec::Zero(), m1, r1, (r1 + r2) * n, Vec(-1, 0.3, 0.2), Vec::Zero(), m2, r2);
    const Budget before = budget(b);
    auto contact_u = [&](const Bodies& q) {
      const Vec s1 = r1 * n, s2 = -r2 * n;
      return Vec(at(q.v, 1) + at(q.w, 1).cross(s2) - at(q.v, 0) - at(q.w, 0).cross(s1));
    };
    const Vec u0 = contact_u(b);
    const Vec ut0 = u0 - u0.dot(n) * n;
    bounce(b, 0, 1, 0.6, et);
    const Vec u1 = contact_u(b);
    const Vec ut1 = u1 - u1.dot(n) * n;
    EXPECT_NEAR(u1.dot(n), -0.6 * u0.dot(n), 1e-14);
    EXPECT_LT((ut1 - et * ut0).norm(), 1e-14) << "et = " << et;
    const Budget after = budget(b);
    EXPECT_LT((after.p - before.p).norm(), 1e-14);
    EXPECT_LT((after.L - before.L).norm(), 1e-14);
    // spin of body 1 from the torque of the tangential impulse J_t at r1 n:
    // J_t = (1 - et) ut0 / (1/mu + r1^2/I1 + r2^2/I2)
    const double mu = m1 * m2 / (m1 + m2), I1 = 0.4 * m1 * r1 * r1, I2 = 0.4 * m2 * r2 * r2;
    const Vec Jt = (1 - et) * ut0 / (1 / mu + r1 * r1 / I1 + r2 * r2 / I2);
    EXPECT_LT((at(b.w, 0) - (r1 * n).cross(Jt) / I1).norm(), 1e-14);
    if (et == 1.0) {
      EXPECT_LT(at(b.w, 1).norm(), 1e-15);  // smooth spheres: no spin
    }
  }
}

TEST(Collisions, TwoBodyFallEnergyBudgetCloses) {
  // Two spheres released at rest 50 m apart fall together and merge, or
  // bounce once with eps_n = 0.5; the mutual potential at contact (merging)
  // and the kinetic energy the collision removes leave the budget through
  // dissipated(), so E + dissipated is the initial energy. The collision's
  // kinetic-energy loss is taken with the orbit's velocities at the contact
  // instant, not the drift's half-step ones: with those the budget was off by
  // up to 1e-2 of E0 (merging, spline, eta 0.004; bouncing 1.5e-2), varying
  // with where in its step the contact fell. Measured now: at most 8.3e-5
  // (merging) and 1.2e-4 (bouncing).
  for (const Collisions& model : {Collisions{Merge{}}, Collisions{bouncing(0.5)}})
    for (auto soft : {octree::Softening::plummer, octree::Softening::spline})
      for (double eta : {0.004, 0.002, 0.001}) {
        Bodies b =
            pair(Vec(0, 0, 0), Vec::Zero(), Vec::Zero(), 1e9, 5.0, Vec(50, 0, 0), Vec::Zero(), Vec::Zero(), 1e9, 5.0);
        Settings s;
        s.gravity = GravityMethod::direct;
        s.tree.softening = soft;
        s.eta = eta;
        s.collisions = model;
        System sys(std::move(b), s);
        const double E0 = sys.totals().energy();
        int guard = 0;
        std::size_t bounces = 0;
        while (sys.bodies().size() > 1 && bounces == 0 && ++guard < 200000) bounces += sys.step(1e30).bounces;
        if (std::holds_alternative<Merge>(model)) ASSERT_EQ(sys.bodies().size(), 1u);
        else ASSERT_EQ(bounces, 1u);
        const double E = sys.totals().energy() + sys.dissipated();
        std::printf("%s, %s eta %.3f: (E + D - E0) / |E0| = %.2e\n", collision_model_name(model),
                    soft == octree::Softening::spline ? "spline" : "plummer", eta, (E - E0) / std::abs(E0));
        EXPECT_NEAR(E, E0, 2e-4 * std::abs(E0));
      }
}

TEST(Collisions, OverlappingSpheresSeparateWithoutDoubleCounting) {
  // Hard case: 1000 spheres placed with random overlaps, moving randomly,
  // bouncing elastically (no gravity): momentum and angular momentum are
  // conserved to round-off, kinetic energy too (eps_n = eps_t = 1), and no
  // pair is resolved twice at one instant.
  Bodies b;
  std::uint64_t s = 12345;
  auto rnd = [&]() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 1000; ++i) {
    const double x[3] = {20 * rnd(), 20 * rnd(), 20 * rnd()}, v[3] = {rnd() - 0.5, rnd() - 0.5, rnd() - 0.5};
    b.add(x, v, 1.0 + rnd(), 0.5 + 0.5 * rnd(), i);
  }
  Settings st = no_gravity(bouncing(1.0, 1.0));
  st.dt = 0.05;
  System sys(std::move(b), st);
  const Budget before = budget(sys.bodies());
  std::size_t collisions = 0;
  for (int k = 0; k < 100; ++k) collisions += sys.step(1e30).collisions;
  const Budget after = budget(sys.bodies());
  EXPECT_GT(collisions, 1000u);
  EXPECT_LT((after.p - before.p).norm(), 1e-12 * before.ke);
  EXPECT_LT((after.L - before.L).norm(), 1e-10 * before.L.norm() + 1e-12);
  EXPECT_NEAR(after.ke, before.ke, 1e-12 * before.ke);
  EXPECT_NEAR(sys.dissipated(), 0.0, 1e-12 * before.ke);
}

TEST(Collisions, HypervelocityPairCrossingInsideOneStepCollides) {
  // Two 1 m spheres 1 km apart at 20 km/s closing speed with a 0.5 m offset:
  // they meet after 0.05 s, far inside a 1 s step; an end-of-step overlap
  // check would miss them (they would be 19 km past each other).
  Bodies b = pair(Vec(0, 0, 0), Vec(1e4, 0, 0), Vec::Zero(), 1.0, 1.0, Vec(1000, 0.5, 0), Vec(-1e4, 0, 0), Vec::Zero(),
                  1.0, 1.0);
  Settings st = no_gravity(bouncing(1.0));
  st.dt = 1.0;
  System sys(std::move(b), st);
  const auto r = sys.step(1e30);
  EXPECT_EQ(r.collisions, 1u);
  // after the elastic bounce they fly apart: body 0 ends with negative x velocity
  EXPECT_LT(sys.bodies().v[0], 0);
  EXPECT_GT(sys.bodies().v[3], 0);
  // and with merging they become one body at the centre of mass
  Bodies c = pair(Vec(0, 0, 0), Vec(1e4, 0, 0), Vec::Zero(), 1.0, 1.0, Vec(1000, 0.5, 0), Vec(-1e4, 0, 0), Vec::Zero(),
                  1.0, 1.0);
  Settings sm = no_gravity(Merge{});
  sm.dt = 1.0;
  System m2(std::move(c), sm);
  EXPECT_EQ(m2.step(1e30).merges, 1u);
  EXPECT_EQ(m2.bodies().size(), 1u);
  EXPECT_NEAR(m2.bodies().x[0], 500.0, 1e-9);
}

TEST(Collisions, NewtonsCradleResolvesSimultaneousContactsInOrder) {
  // Five touching equal spheres in a row, the first hit by a sixth: with
  // eps_n = 1 the momentum travels down the row and only the last one leaves
  // (several collisions per body inside one step, in time order).
  Bodies b;
  for (int i = 0; i < 5; ++i) {
    const double x[3] = {2.0 * i, 0, 0}, v[3] = {0, 0, 0};
    b.add(x, v, 1.0, 1.0, i);
  }
  const double x[3] = {-2.5, 0, 0}, v[3] = {1, 0, 0};
  b.add(x, v, 1.0, 1.0, 5);
  Settings st = no_gravity(bouncing(1.0));
  st.dt = 1.0;
  System sys(std::move(b), st);
  const auto r = sys.step(1e30);
  EXPECT_EQ(r.collisions, 5u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(sys.bodies().v[3 * i], 0.0, 1e-14) << i;
  EXPECT_NEAR(sys.bodies().v[3 * 4], 1.0, 1e-14);
  EXPECT_NEAR(sys.bodies().v[3 * 5], 0.0, 1e-14);
}

TEST(Collisions, CrowdedHotCloudGivesTheSameStateOnOneAndTwoThreads) {
  // Hard case for the event-driven drift: 4000 spheres filling 20 % of a
  // cloud with random velocities of 0.3 escape speeds, so that every step
  // resolves over a hundred mergers (like the collision-heavy benchmark of
  // docs/performance.md, smaller and denser). The events are resolved in time
  // order on one thread while the candidate pairs, their first predictions
  // and the mergers' potential-energy terms are computed in parallel: the
  // state after ten steps must be the same to the bit on one and two
  // threads. E + dissipated must stay the initial energy: the mergers'
  // mutual and neighbour potentials leave through dissipated(). Measured:
  // 7.9e-4 of |E0| (tree forces and the step; the serial bookkeeping before
  // this one gave 7.8e-4 and the same bodies to the bit); without the
  // neighbour terms 4.7e-3, without any potential term 9.3e-3.
  const std::size_t n = 4000;
  const double rho = 2000, m = 1e7, M = m * n, rb = std::cbrt(3 * m / (4 * M_PI * rho));
  const double R = rb * std::cbrt(n / 0.2), G = 6.6743e-11, v_esc = std::sqrt(2 * G * M / R);
  struct Run {
    Bodies b;
    double dissipated, E0, E;
    std::size_t merges;
  };
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Settings s;
    s.collisions = Merge{};
    System sys(uniform_cloud(n, M, R, rho, 0.3 * v_esc, 0.0, 3), s);
    Run r{{}, 0, sys.totals().energy(), 0, 0};
    for (int k = 0; k < 10; ++k) r.merges += sys.step(1e30).merges;
    r.b = sys.bodies();
    r.dissipated = sys.dissipated();
    r.E = sys.totals().energy();
    return r;
  };
  const int threads = omp_get_max_threads();
  const Run one = run(1), two = run(2);
  omp_set_num_threads(threads);
  std::printf("mergers in 10 steps: %zu (1 thread), %zu (2 threads); (E + D - E0) / |E0| = %.2e\n", one.merges,
              two.merges, (one.E + one.dissipated - one.E0) / std::abs(one.E0));
  ASSERT_GT(one.merges, 1000u);
  ASSERT_EQ(one.merges, two.merges);
  ASSERT_EQ(one.b.size(), two.b.size());
  for (std::size_t k = 0; k < 3 * one.b.size(); ++k) {
    ASSERT_EQ(one.b.x[k], two.b.x[k]) << "position component " << k;
    ASSERT_EQ(one.b.v[k], two.b.v[k]) << "velocity component " << k;
    ASSERT_EQ(one.b.w[k], two.b.w[k]) << "spin component " << k;
  }
  for (std::size_t i = 0; i < one.b.size(); ++i) {
    ASSERT_EQ(one.b.m[i], two.b.m[i]) << "mass of body " << i;
    ASSERT_EQ(one.b.id[i], two.b.id[i]) << "id of body " << i;
  }
  EXPECT_EQ(one.dissipated, two.dissipated);
  EXPECT_NEAR(one.E + one.dissipated, one.E0, 1.2e-3 * std::abs(one.E0));
}
