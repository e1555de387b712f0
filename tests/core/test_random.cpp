// SPDX-License-Identifier: GPL-3.0-or-later
// Random streams: the generators against their published reference outputs,
// reproducibility, independence, thread-count invariance and basic statistics.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <vector>

#include "rubble/core/random.hpp"

using namespace rubble;

TEST(Random, SplitMix64MatchesReference) {
  // First output of SplitMix64 seeded with 0 (Vigna's splitmix64.c).
  EXPECT_EQ(splitmix64(0), 0xe220a8397b1dcdafULL);
}

TEST(Random, Xoshiro256StarStarMatchesReference) {
  // xoshiro256** from state {1, 2, 3, 4} (Blackman & Vigna's reference code).
  auto r = RandomStream::from_state({1, 2, 3, 4});
  EXPECT_EQ(r.next_u64(), 11520ULL);
  EXPECT_EQ(r.next_u64(), 0ULL);
  EXPECT_EQ(r.next_u64(), 1509978240ULL);
  EXPECT_EQ(r.next_u64(), 1215971899390074240ULL);
}

TEST(Random, StreamsAreReproducibleAndIndependent) {
  RandomStreams a(12345), b(12345), c(12346);
  auto s1 = a.stream("flaws", 7), s2 = b.stream("flaws", 7);
  auto s3 = a.stream("flaws", 8), s4 = a.stream("jitter", 7), s5 = c.stream("flaws", 7);
  auto s6 = a.rank_stream("flaws", 0), s7 = a.rank_stream("flaws", 1);
  for (int k = 0; k < 100; ++k) {
    auto x = s1.next_u64();
    EXPECT_EQ(x, s2.next_u64());
    EXPECT_NE(x, s3.next_u64());
    EXPECT_NE(x, s4.next_u64());
    EXPECT_NE(x, s5.next_u64());
    EXPECT_NE(s6.next_u64(), s7.next_u64());
  }
}

TEST(Random, SameNumbersForOneAndTwoThreads) {
  RandomStreams streams(99);
  const int n = 20000;
  auto fill = [&](int threads) {
    std::vector<double> v(n);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 37)
    for (int i = 0; i < n; ++i) {
      auto s = streams.stream("lattice_jitter", static_cast<std::uint64_t>(i));
      v[static_cast<size_t>(i)] = s.uniform() + s.normal();
    }
    return v;
  };
  auto one = fill(1), two = fill(2);
  for (int i = 0; i < n; ++i) ASSERT_EQ(one[static_cast<size_t>(i)], two[static_cast<size_t>(i)]) << i;
}

TEST(Random, DistributionsHaveTheRightMoments) {
  RandomStreams streams(2024);
  auto s = streams.stream("moments");
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, se = 0;
  for (int k = 0; k < n; ++k) {
    double u = s.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    double z = s.normal();
    sn += z;
    sn2 += z * z;
    se += s.exponential(2.0);
  }
  // 5-sigma bounds: a broken generator or transform fails, a correct one passes
  // with probability 1 - 6e-7 (and the seed is fixed).
  EXPECT_NEAR(su / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(su2 / n, 1.0 / 3, 5 * std::sqrt((1.0 / 5 - 1.0 / 9) / n));
  EXPECT_NEAR(sn / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sn2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(se / n, 2.0, 5 * 2.0 / std::sqrt(n));
}

TEST(Random, BelowIsUniformByChiSquare) {
  auto s = RandomStreams(5).stream("below");
  const int bins = 10, n = 100000;
  std::vector<int> count(bins, 0);
  for (int k = 0; k < n; ++k) ++count[s.below(bins)];
  double chi2 = 0;
  for (int c : count) chi2 += (c - n / bins) * double(c - n / bins) / (n / bins);
  EXPECT_LT(chi2, 27.88);  // chi-square, 9 degrees of freedom, p = 0.001
}
