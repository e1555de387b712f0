// SPDX-License-Identifier: GPL-3.0-or-later
// Cell-list neighbour search against the O(N^2) brute-force search, for
// uniform, strongly varying (one grid per smoothing-length level) and sparse
// smoothing lengths; and the Morton order is a permutation that keeps keys
// sorted.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "rubble/core/random.hpp"
#include "rubble/core/sfc.hpp"
#include "rubble/hydro/neighbours.hpp"

using namespace rubble;
using namespace rubble::hydro;

namespace {
// Half lists: every pair of the brute-force search in exactly one of its
// particles' half lists, and a half list reaches only its own slab and the
// next (the last slab reaches the first when the slab axis is periodic), which
// is what lets the pair loop run the even slabs, then the odd ones,
// concurrently. With smoothing-length levels only the full lists.
void compare_full(const CellList& cl, const std::vector<std::vector<std::uint32_t>>& ref) {
  NeighbourList nb;
  std::vector<bool> seen(ref.size(), false);
  for (std::size_t k = 0; k < ref.size(); ++k) {
    const std::uint32_t i = cl.particle(k);
    ASSERT_FALSE(seen[i]) << "particle " << i << " twice in the cell order";
    seen[i] = true;
    const std::size_t m = cl.gather(k, nb, false);
    for (std::size_t q = 0; q < m; ++q)
      ASSERT_NEAR(nb.r2[q], nb.dx[q] * nb.dx[q] + nb.dy[q] * nb.dy[q] + nb.dz[q] * nb.dz[q], 1e-12);
    std::vector<std::uint32_t> all(nb.j.begin(), nb.j.begin() + static_cast<std::ptrdiff_t>(m));
    std::sort(all.begin(), all.end());
    ASSERT_EQ(all, ref[i]) << "particle " << i << " (full list)";
  }
}

void compare_half(const CellList& cl, const std::vector<std::vector<std::uint32_t>>& ref, bool wrap) {
  compare_full(cl, ref);
  if (!cl.half_lists()) {
    NeighbourList scratch;
    EXPECT_THROW(cl.gather(0, scratch, true), std::logic_error);
    return;
  }
  const std::size_t n = ref.size(), slabs = cl.slabs();
  ASSERT_GE(slabs, 1u);
  ASSERT_EQ(cl.slab_begin(0), 0u);
  ASSERT_EQ(cl.slab_begin(slabs), n);
  EXPECT_EQ(cl.slabs_wrap(), wrap);
  if (wrap) {
    EXPECT_TRUE(slabs % 2 == 0) << slabs << " slabs";
  }
  std::vector<std::size_t> slab_of(n);
  for (std::size_t s = 0; s < slabs; ++s)
    for (std::size_t k = cl.slab_begin(s); k < cl.slab_begin(s + 1); ++k) slab_of[cl.particle(k)] = s;
  std::vector<std::vector<std::uint32_t>> got(n);
  NeighbourList nb;
  std::size_t total = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = cl.particle(k);
    const std::size_t m = cl.gather(k, nb, true);
    ASSERT_LE(m, nb.j.size());
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t j = nb.j[q];
      ASSERT_NE(j, i);
      EXPECT_NEAR(nb.r2[q], nb.dx[q] * nb.dx[q] + nb.dy[q] * nb.dy[q] + nb.dz[q] * nb.dz[q], 1e-12);
      got[i].push_back(j);
      got[j].push_back(i);
      const std::size_t si = slab_of[i], sj = slab_of[j];
      const bool reach = sj == si || sj == si + 1 || (wrap && si == slabs - 1 && sj == 0);
      EXPECT_TRUE(reach) << "particle " << i << " in slab " << si << " reaches slab " << sj;
    }
    total += m;
  }
  std::size_t full = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::sort(got[i].begin(), got[i].end());
    ASSERT_EQ(got[i], ref[i]) << "particle " << i << " (each pair exactly once in the half lists)";
    full += ref[i].size();
  }
  EXPECT_EQ(2 * total, full);
}

void compare(const std::vector<double>& x, const std::vector<double>& H, std::size_t levels) {
  CellList cl;
  cl.build(x, H);
  EXPECT_EQ(cl.levels(), levels);
  EXPECT_EQ(cl.half_lists(), levels == 1);
  auto ref = brute_force_neighbours(x, H);
  std::size_t total = 0;
  for (std::size_t i = 0; i < H.size(); ++i) {
    std::vector<std::uint32_t> got;
    cl.for_each_neighbour(i, [&](std::uint32_t j, double dx, double dy, double dz, double r2) {
      EXPECT_NEAR(r2, dx * dx + dy * dy + dz * dz, 1e-12);
      got.push_back(j);
    });
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, ref[i]) << "particle " << i;
    total += got.size();
    // Symmetry of the gather-scatter criterion.
    for (auto j : ref[i]) ASSERT_TRUE(std::binary_search(ref[j].begin(), ref[j].end(), i));
  }
  EXPECT_GT(total, 0u);
  compare_half(cl, ref, false);
}
}  // namespace

TEST(Neighbours, UniformSmoothingLengthsMatchBruteForce) {
  auto s = RandomStreams(1).stream("positions");
  std::vector<double> x, H;
  for (int i = 0; i < 1500; ++i) {
    for (int d = 0; d < 3; ++d) x.push_back(s.uniform(-1, 1));
    H.push_back(0.2);
  }
  compare(x, H, 1);
}

TEST(Neighbours, VariableSmoothingLengthsMatchBruteForce) {
  auto s = RandomStreams(2).stream("positions");
  std::vector<double> x, H;
  for (int i = 0; i < 1500; ++i) {
    double r = std::pow(s.uniform(), 2.0);  // dense core, sparse halo
    double th = std::acos(s.uniform(-1, 1)), ph = s.uniform(0, 2 * M_PI);
    x.insert(x.end(), {r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)});
    H.push_back(0.02 + 0.3 * r * s.uniform());  // h varies by more than 10x
  }
  // Levels by floor(log2(H / H_min)), the median H in level 0 or 1.
  const auto [lo, hi] = std::minmax_element(H.begin(), H.end());
  compare(x, H, static_cast<std::size_t>(std::ilogb(*hi / *lo)) + 1);
}

TEST(Neighbours, CellOrderIsTheSameOnOneAndTwoThreads) {
  // Above 32768 particles the counting sort into cells runs on every thread
  // (each counts and places a contiguous range): the cell order, the cells'
  // ranges and the lists must be those of one thread, for one grid and for
  // smoothing-length levels.
  auto s = RandomStreams(7).stream("positions");
  const std::size_t n = 40000;
  std::vector<double> x, H1, H2;
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) x.push_back(s.uniform(-1, 1));
    H1.push_back(0.08);
    H2.push_back(0.04 + 0.2 * std::pow(s.uniform(), 4.0));
  }
  const int threads = omp_get_max_threads();
  for (const auto* H : {&H1, &H2}) {
    CellList one, two;
    omp_set_num_threads(1);
    one.build(x, *H, PeriodicBox{});
    omp_set_num_threads(2);
    two.build(x, *H, PeriodicBox{});
    omp_set_num_threads(threads);
    ASSERT_EQ(one.cells(), two.cells());
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(one.particle(k), two.particle(k)) << "cell position " << k;
    NeighbourList a, b;
    for (std::size_t k = 0; k < n; k += 97) {
      const std::size_t ma = one.gather(k, a, false), mb = two.gather(k, b, false);
      ASSERT_EQ(ma, mb) << "cell position " << k;
      for (std::size_t q = 0; q < ma; ++q) ASSERT_EQ(a.j[q], b.j[q]);
    }
  }
}

TEST(Neighbours, SparseCloudKeepsTheGridSmall) {
  // Two small clumps far apart: the grid must not have (distance/H)^3 cells.
  auto s = RandomStreams(3).stream("positions");
  std::vector<double> x, H;
  for (int i = 0; i < 400; ++i) {
    double off = i < 200 ? 0.0 : 1e4;
    for (int d = 0; d < 3; ++d) x.push_back(off + s.uniform(0, 1));
    H.push_back(0.3);
  }
  CellList cl;
  cl.build(x, H);
  EXPECT_LE(cl.cells(), 2 * 400u + 64u);
  compare(x, H, 1);
}

TEST(SpaceFillingCurve, MortonOrderIsASortedPermutation) {
  EXPECT_EQ(sfc::morton_encode(1, 0, 0), 1u);
  EXPECT_EQ(sfc::morton_encode(0, 1, 0), 2u);
  EXPECT_EQ(sfc::morton_encode(0, 0, 1), 4u);
  EXPECT_EQ(sfc::morton_encode(3, 3, 3), 63u);
  auto s = RandomStreams(4).stream("positions");
  std::vector<double> x;
  for (int i = 0; i < 1000; ++i)
    for (int d = 0; d < 3; ++d) x.push_back(s.uniform(-5, 5));
  auto order = sfc::morton_order(x);
  auto keys = sfc::morton_keys(x);
  std::vector<std::uint32_t> sorted(order);
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
  for (std::size_t k = 1; k < order.size(); ++k) ASSERT_LE(keys[order[k - 1]], keys[order[k]]);
}

TEST(Neighbours, PeriodicBoxMatchesBruteForceWithNearestImages) {
  auto s = RandomStreams(5).stream("positions");
  PeriodicBox box;
  box.periodic[0] = true;  // x and z periodic, y open
  box.periodic[2] = true;
  box.lo[0] = -1.0;
  box.hi[0] = 1.0;
  box.lo[2] = 0.0;
  box.hi[2] = 0.9;
  std::vector<double> x, H;
  for (int i = 0; i < 1200; ++i) {
    x.insert(x.end(), {s.uniform(-1.0, 1.0), s.uniform(-0.5, 0.5), s.uniform(0.0, 0.9)});
    H.push_back(0.1 + 0.1 * s.uniform());
  }
  CellList cl;
  cl.build(x, H, box);
  auto ref = brute_force_neighbours(x, H, box);
  std::size_t across = 0;
  for (std::size_t i = 0; i < H.size(); ++i) {
    std::vector<std::uint32_t> got;
    cl.for_each_neighbour(i, [&](std::uint32_t j, double dx, double, double dz, double) {
      got.push_back(j);
      EXPECT_LE(std::fabs(dx), 1.0);
      EXPECT_LE(std::fabs(dz), 0.45);
      if (std::fabs(x[3 * i] - x[3 * j]) > 1.0) ++across;  // found through the boundary
    });
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, ref[i]) << "particle " << i;
  }
  EXPECT_GT(across, 0u);
  compare_half(cl, ref, true);
  // Slabs are cut along the axis with the most cells (x, periodic); an odd
  // number of planes (period 2.2, cell edge 0.2: 11) puts the last two in one
  // slab.
  box.hi[0] = 1.2;
  std::vector<double> x1, H1;
  for (int i = 0; i < 1200; ++i) {
    x1.insert(x1.end(), {s.uniform(-1.0, 1.2), s.uniform(-0.5, 0.5), s.uniform(0.0, 0.9)});
    H1.push_back(i == 0 ? 0.2 : 0.1 + 0.1 * s.uniform());
  }
  CellList odd;
  odd.build(x1, H1, box);
  EXPECT_EQ(odd.slabs(), 10u);
  compare_half(odd, brute_force_neighbours(x1, H1, box), true);
  // A period shorter than three support radii is refused.
  std::vector<double> big(H.size(), 0.4);
  EXPECT_THROW(cl.build(x, big, box), std::invalid_argument);
}

TEST(Neighbours, SmoothingLengthsWithAScaleMatchSupportRadii) {
  // build(h, scale 2) is the search over support radii 2h (what the SPH uses).
  auto s = RandomStreams(6).stream("positions");
  std::vector<double> x, h, H;
  for (int i = 0; i < 800; ++i) {
    for (int d = 0; d < 3; ++d) x.push_back(s.uniform(-1, 1));
    h.push_back(0.05 + 0.1 * s.uniform());
    H.push_back(2.0 * h.back());
  }
  CellList cl;
  cl.build(x, h, {}, 2.0);
  auto ref = brute_force_neighbours(x, H);
  for (std::size_t i = 0; i < h.size(); ++i) {
    std::vector<std::uint32_t> got;
    cl.for_each_neighbour(i, [&](std::uint32_t j, double, double, double, double) { got.push_back(j); });
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, ref[i]) << "particle " << i;
  }
  compare_half(cl, ref, false);
}
