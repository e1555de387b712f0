// SPDX-License-Identifier: GPL-3.0-or-later
// Reproducible random streams.
//
// One seed makes a RandomStreams; from it, stream(purpose, index) gives an
// independent generator for each purpose ("flaws", "lattice_jitter", ...) and
// each index (a particle id, a sample number, a task id). Because a particle's
// numbers depend only on (seed, purpose, index), results are identical whatever
// the thread count or rank count, and whichever thread handles which particle.
//
// The generator is xoshiro256** (Blackman & Vigna 2018), seeded through
// SplitMix64 from a hash of (seed, purpose, index). Distributions are computed
// here, not with <random>'s, whose algorithms differ between standard libraries.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace rubble {

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t key);
  /// A generator with this exact xoshiro256** state (for reference tests).
  static RandomStream from_state(const std::array<std::uint64_t, 4>& state);

  std::uint64_t next_u64();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Standard normal (Marsaglia polar method).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  /// Exponential with the given mean.
  double exponential(double mean);
  /// Uniform integer in [0, n) without modulo bias (Lemire 2019).
  std::uint64_t below(std::uint64_t n);

 private:
  std::array<std::uint64_t, 4> s_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

class RandomStreams {
 public:
  explicit RandomStreams(std::uint64_t seed) : seed_(seed) {}
  std::uint64_t seed() const { return seed_; }
  /// The stream for (purpose, index); the same arguments give the same stream.
  RandomStream stream(std::string_view purpose, std::uint64_t index = 0) const;
  /// A stream private to an MPI rank, for work that is itself per rank.
  RandomStream rank_stream(std::string_view purpose, int rank) const;

 private:
  std::uint64_t seed_;
};

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
std::uint64_t splitmix64(std::uint64_t x);
/// 64-bit FNV-1a hash of a string (for purpose names).
std::uint64_t hash_name(std::string_view name);

}  // namespace rubble
