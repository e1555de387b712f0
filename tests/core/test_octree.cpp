// SPDX-License-Identifier: GPL-3.0-or-later
// The shared octree: softening kernels against their defining formulas, tree
// gravity against direct summation (error percentiles over θ and multipole
// order), thread-count invariance, and the close-pair query against brute force.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <vector>

#include "rubble/core/octree.hpp"
#include "rubble/core/random.hpp"

using namespace rubble;
using namespace rubble::octree;

namespace {
// A clustered distribution: a Plummer sphere (scale 1, Plummer 1911 sampling)
// and two dense Plummer clumps (scale 0.05) off-centre, equal-mass points.
std::vector<double> clustered(std::size_t n, std::uint64_t seed) {
  RandomStreams rs(seed);
  auto r = rs.stream("octree-test");
  std::vector<double> x;
  x.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    double a = 1.0, c[3] = {0, 0, 0};
    if (i % 5 == 3) a = 0.05, c[0] = 1.5;
    if (i % 5 == 4) a = 0.05, c[1] = -1.0, c[2] = 0.7;
    double u = r.uniform(1e-6, 1.0);
    double rad = a / std::sqrt(std::pow(u, -2.0 / 3.0) - 1.0);
    rad = std::min(rad, 20.0 * a);
    double ct = r.uniform(-1, 1), ph = r.uniform(0, 2 * M_PI), st = std::sqrt(1 - ct * ct);
    x.push_back(c[0] + rad * st * std::cos(ph));
    x.push_back(c[1] + rad * st * std::sin(ph));
    x.push_back(c[2] + rad * ct);
  }
  return x;
}

std::vector<double> relative_errors(const std::vector<double>& a, const std::vector<double>& ref) {
  std::vector<double> e(ref.size() / 3);
  for (std::size_t i = 0; i < e.size(); ++i) {
    double d2 = 0, r2 = 0;
    for (int k = 0; k < 3; ++k) {
      d2 += (a[3 * i + k] - ref[3 * i + k]) * (a[3 * i + k] - ref[3 * i + k]);
      r2 += ref[3 * i + k] * ref[3 * i + k];
    }
    e[i] = std::sqrt(d2 / r2);
  }
  std::sort(e.begin(), e.end());
  return e;
}
double percentile(const std::vector<double>& sorted, double p) {
  return sorted[static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1))];
}
}  // namespace

TEST(Octree, SplineSofteningIsNewtonianBeyondItsSupportAndConsistent) {
  // GADGET-2 cubic-spline softening (Springel 2005): exactly Newtonian for
  // r >= h; inside, the force is minus the derivative of the potential.
  const double h = 2.0;
  for (double r : {2.0, 2.5, 7.0}) {
    auto k = pair_kernel(Softening::spline, r * r, h);
    EXPECT_NEAR(k.g, 1 / (r * r * r), 1e-12 / (r * r * r));
    EXPECT_NEAR(k.p, 1 / r, 1e-12 / r);
  }
  for (double r : {0.05, 0.4, 0.99, 1.0, 1.01, 1.5, 1.999}) {
    const double dr = 1e-6;
    auto kp = pair_kernel(Softening::spline, (r + dr) * (r + dr), h),
         km = pair_kernel(Softening::spline, (r - dr) * (r - dr), h);
    auto k = pair_kernel(Softening::spline, r * r, h);
    // a_r = -G m g r and phi = -G m p, so -dphi/dr = a_r gives dp/dr = -g r
    EXPECT_NEAR((kp.p - km.p) / (2 * dr), -k.g * r, 1e-6) << "r = " << r;
  }
  // finite at the centre: p(0) = 2.8/h (GADGET-2's W(0) = -2.8)
  EXPECT_NEAR(pair_kernel(Softening::spline, 0.0, h).p, 2.8 / h, 1e-12);
  auto pl = pair_kernel(Softening::plummer, 9.0, 4.0);
  EXPECT_NEAR(pl.p, 1.0 / 5.0, 1e-15);
  EXPECT_NEAR(pl.g, 1.0 / 125.0, 1e-15);
}

TEST(Octree, TreeForceErrorAgainstDirectSummation) {
  // Reference: direct summation with the same pair kernel. 2e4 points, 60 %
  // in a Plummer sphere and 40 % in two dense clumps, Plummer softening 1e-4.
  // Bound: median relative error <= 5e-4 with quadrupoles
  // at theta = 0.5. A wrong quadrupole (a sign, a missing trace term or a
  // moment about the wrong centre) leaves at best the monopole's error, which
  // is measured here too and must be at least 3x larger at every theta.
  const std::size_t n = 20000;
  auto x = clustered(n, 7);
  std::vector<double> m(n, 1.0 / n), eps(n, 1e-4);
  GravitySettings s;
  s.G = 1.0;
  std::vector<double> ref(3 * n), pref(n);
  direct_gravity(s, x, m, eps, ref, pref);

  Octree tree(8, 32);
  tree.build(x, m, eps);
  std::vector<double> acc(3 * n), pot(n);
  double previous_quad_median = 0;
  for (double theta : {0.3, 0.5, 0.7}) {
    double med[2], p99[2];
    for (int order : {0, 2}) {
      s.theta = theta;
      s.order = order;
      auto st = tree.gravity(s, acc, pot);
      auto e = relative_errors(acc, ref);
      med[order / 2] = percentile(e, 0.5);
      p99[order / 2] = percentile(e, 0.99);
      double pe = 0;
      for (std::size_t i = 0; i < n; ++i) pe = std::max(pe, std::abs(pot[i] / pref[i] - 1));
      std::printf(
          "theta %.1f order %d: median %.2e  90%% %.2e  99%% %.2e  max|dphi/phi| %.1e  (%.0f cells + %.0f particles "
          "per particle)\n",
          theta, order, med[order / 2], percentile(e, 0.9), p99[order / 2], pe, st.cells_per_particle,
          st.particles_per_particle);
      EXPECT_LT(pe, order == 2 ? 2e-3 : 1e-2);  // sanity bound on the worst potential
    }
    EXPECT_GT(med[0], 3 * med[1]) << "theta " << theta << ": quadrupole no better than monopole";
    EXPECT_GT(med[1], previous_quad_median) << "error must grow with theta";
    previous_quad_median = med[1];
    if (theta == 0.5) {
      // measured 1.75e-4 and 1.40e-3 (one evaluation on fixed positions:
      // the same on any host to rounding); bounds 1.5 times those
      EXPECT_LT(med[1], 2.6e-4);
      EXPECT_LT(p99[1], 2.1e-3);
    }
  }
}

TEST(Octree, SmallOpeningAngleConvergesToDirectAndSplineSofteningToo) {
  const std::size_t n = 3000;
  auto x = clustered(n, 11);
  std::vector<double> m(n), h(n);
  for (std::size_t i = 0; i < n; ++i) m[i] = 1.0 + 0.5 * std::sin(double(i)), h[i] = 0.01 + 0.02 * (i % 7) / 7.0;
  for (auto soft : {Softening::plummer, Softening::spline}) {
    GravitySettings s;
    s.G = 1.0;
    s.softening = soft;
    s.theta = 0.1;
    // Plummer softening never becomes Newtonian, and a cell's monopole uses
    // its largest length, so the Plummer case uses one length for all.
    if (soft == Softening::plummer) std::fill(h.begin(), h.end(), 0.02);
    std::vector<double> ref(3 * n), acc(3 * n), pref(n), pot(n);
    direct_gravity(s, x, m, h, ref, pref);
    Octree tree(4, 16);
    tree.build(x, m, h);
    tree.gravity(s, acc, pot);
    auto e = relative_errors(acc, ref);
    std::printf("%s: 99%% %.2e max %.2e\n", soft == Softening::plummer ? "plummer" : "spline", percentile(e, 0.99),
                e.back());
    // measured 99 %: 7.51e-6 (Plummer), 7.31e-6 (spline); largest 1.82e-5,
    // 1.97e-5; bounds 1.5 times the larger of each
    EXPECT_LT(percentile(e, 0.99), 1.13e-5);
    EXPECT_LT(e.back(), 3e-5);
  }
}

TEST(Octree, RelativeOpeningCriterionMeetsItsTolerance) {
  // GADGET-2's criterion bounds each cell's force error relative to the
  // particle's total acceleration: the median error stays near alpha or below.
  const std::size_t n = 10000;
  auto x = clustered(n, 3);
  std::vector<double> m(n, 1.0), eps(n, 1e-4);
  GravitySettings s;
  s.G = 1.0;
  std::vector<double> ref(3 * n), acc(3 * n);
  direct_gravity(s, x, m, eps, ref, {});
  Octree tree;
  tree.build(x, m, eps);
  s.opening = Opening::relative;
  double last = 1;
  for (double alpha : {1e-2, 1e-3}) {
    s.relative_tolerance = alpha;
    tree.gravity(s, acc, {}, ref);
    auto e = relative_errors(acc, ref);
    std::printf("alpha %.0e: median %.2e 99%% %.2e\n", alpha, percentile(e, 0.5), percentile(e, 0.99));
    EXPECT_LT(percentile(e, 0.5), alpha);
    EXPECT_LT(percentile(e, 0.5), last);
    last = percentile(e, 0.5);
  }
  EXPECT_THROW(tree.gravity(s, acc, {}), std::invalid_argument);  // needs old accelerations
}

TEST(Octree, ResultsDoNotDependOnTheThreadCount) {
  // The walk shares groups between threads and the build makes subtrees in
  // parallel on several threads (one recursion on one): trees built and
  // walked on one and two threads give the same nodes and the same sums.
  const std::size_t n = 5000;
  auto x = clustered(n, 5);
  std::vector<double> m(n, 2.0), eps(n, 1e-3);
  const int threads = omp_get_max_threads();
  Octree one, two;
  omp_set_num_threads(1);
  one.build(x, m, eps);
  omp_set_num_threads(2);
  two.build(x, m, eps);
  ASSERT_EQ(one.node_count(), two.node_count());
  GravitySettings s;
  std::vector<double> a1(3 * n), a2(3 * n), a3(3 * n), p1(n), p2(n), p3(n);
  omp_set_num_threads(1);
  one.gravity(s, a1, p1);
  omp_set_num_threads(2);
  one.gravity(s, a2, p2);
  two.gravity(s, a3, p3);
  omp_set_num_threads(threads);
  EXPECT_EQ(a1, a2);
  EXPECT_EQ(p1, p2);
  EXPECT_EQ(a1, a3) << "a tree built on two threads walks to other sums";
  EXPECT_EQ(p1, p3);
}

TEST(Octree, DegenerateSetsStayFinite) {
  // Coincident points (deeper than the key resolution), one point, none.
  std::vector<double> x(3 * 100, 0.25), m(100, 1.0), eps(100, 0.0);
  x[0] = 1.0;  // one point apart
  Octree tree(8, 32);
  tree.build(x, m, eps);
  std::vector<double> acc(300), pot(100);
  GravitySettings s;
  s.G = 1.0;
  tree.gravity(s, acc, pot);
  for (double a : acc) EXPECT_TRUE(std::isfinite(a));
  // the lone point feels 99 masses at 0.75 (the sums are single precision: 1e-6)
  EXPECT_NEAR(acc[0], -99.0 / (0.75 * 0.75), 1e-6 * 99.0 / (0.75 * 0.75));
  EXPECT_NEAR(acc[3], 1.0 / (0.75 * 0.75), 1e-6 / (0.75 * 0.75));
  std::vector<double> one = {1, 2, 3}, m1 = {1}, a1(3);
  tree.build(one, m1, {});
  tree.gravity(s, a1, {});
  EXPECT_EQ(a1, std::vector<double>(3, 0.0));
  tree.build({}, {}, {});
  std::vector<double> none;
  tree.gravity(s, none, {});
}

TEST(Octree, ClosePairsMatchBruteForce) {
  const std::size_t n = 3000;
  auto x = clustered(n, 9);
  std::vector<double> reach(n);
  for (std::size_t i = 0; i < n; ++i) reach[i] = 0.005 + 0.03 * ((i * 37) % 11) / 11.0;
  Octree tree(8, 32);
  tree.build(x, {}, {}, reach);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs, brute;
  tree.close_pairs(pairs);
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (x[3 * i + k] - x[3 * j + k]) * (x[3 * i + k] - x[3 * j + k]);
      if (d2 <= (reach[i] + reach[j]) * (reach[i] + reach[j])) brute.emplace_back(i, j);
    }
  EXPECT_GT(brute.size(), 1000u);
  EXPECT_EQ(pairs, brute);
  // a gravity tree given the reach afterwards answers the same
  std::vector<double> m(n, 1.0);
  Octree gtree;
  gtree.build(x, m, {});
  gtree.set_reach(reach);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> again;
  gtree.close_pairs(again);
  EXPECT_EQ(again, brute);
  // and visited one by one (from several threads)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> visited;
  std::mutex lock;
  gtree.visit_close_pairs([&](std::uint32_t a, std::uint32_t b) {
    std::lock_guard<std::mutex> g(lock);
    visited.emplace_back(std::min(a, b), std::max(a, b));
  });
  std::sort(visited.begin(), visited.end());
  EXPECT_EQ(visited, brute);
  // a tree whose softening is the reach (an N-body tree: both the radii)
  // shares one array for both, built with it or given it afterwards
  Octree stree;
  stree.build(x, m, reach, reach);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> shared;
  stree.close_pairs(shared);
  EXPECT_EQ(shared, brute);
  stree.build(x, m, reach);
  stree.set_reach(reach);
  stree.close_pairs(shared);
  EXPECT_EQ(shared, brute);
  // and a function for the reach answers as the array
  stree.set_reach([&](std::uint32_t i) { return reach[i]; });
  stree.close_pairs(shared);
  EXPECT_EQ(shared, brute);

  // point queries against the same brute force
  for (std::uint32_t i = 0; i < n; i += 97) {
    const double p[3] = {x[3 * i] + 0.01, x[3 * i + 1], x[3 * i + 2]}, radius = 0.02;
    std::vector<std::uint32_t> got, want;
    tree.query(p, radius, got);
    std::sort(got.begin(), got.end());
    for (std::uint32_t j = 0; j < n; ++j) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (x[3 * j + k] - p[k]) * (x[3 * j + k] - p[k]);
      if (d2 <= (radius + reach[j]) * (radius + reach[j])) want.push_back(j);
    }
    EXPECT_EQ(got, want);
  }
  // then a small set (walked on one thread): no pair of the large one remains
  std::vector<double> few = {0, 0, 0, 0.5, 0, 0, 5, 0, 0}, few_reach(3, 0.3);
  tree.build(few, {}, {}, few_reach);
  tree.close_pairs(pairs);
  EXPECT_EQ(pairs, (std::vector<std::pair<std::uint32_t, std::uint32_t>>{{0, 1}}));
}
