// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/core/random.hpp"

#include <cmath>

namespace rubble {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t hash_name(std::string_view name) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : name) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

namespace {
__extension__ typedef unsigned __int128 u128;  // GCC/Clang extension
inline std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

RandomStream::RandomStream(std::uint64_t key) {
  std::uint64_t x = key;
  for (auto& w : s_) {
    x = splitmix64(x);
    w = x;
  }
  if ((s_[0] | s_[1] | s_[2] | s_[3]) == 0) s_[0] = 1;  // the all-zero state is forbidden
}

RandomStream RandomStream::from_state(const std::array<std::uint64_t, 4>& state) {
  RandomStream r(0);
  r.s_ = state;
  return r;
}

std::uint64_t RandomStream::next_u64() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double RandomStream::uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double RandomStream::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

double RandomStream::exponential(double mean) { return -mean * std::log1p(-uniform()); }

std::uint64_t RandomStream::below(std::uint64_t n) {
  if (n == 0) return 0;
  u128 m = static_cast<u128>(next_u64()) * n;
  auto low = static_cast<std::uint64_t>(m);
  if (low < n) {
    std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      m = static_cast<u128>(next_u64()) * n;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

RandomStream RandomStreams::stream(std::string_view purpose, std::uint64_t index) const {
  std::uint64_t k = splitmix64(seed_ ^ splitmix64(hash_name(purpose)));
  return RandomStream(splitmix64(k ^ splitmix64(index + 0x632be59bd9b4e019ULL)));
}

RandomStream RandomStreams::rank_stream(std::string_view purpose, int rank) const {
  std::uint64_t k = splitmix64(seed_ ^ splitmix64(hash_name(purpose) ^ 0x5851f42d4c957f2dULL));
  return RandomStream(splitmix64(k ^ splitmix64(static_cast<std::uint64_t>(rank))));
}

}  // namespace rubble
