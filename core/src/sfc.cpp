// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/core/sfc.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rubble::sfc {
namespace {
std::uint64_t spread(std::uint32_t v) {
  std::uint64_t x = v & 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}
}  // namespace

std::uint64_t morton_encode(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return spread(x) | (spread(y) << 1) | (spread(z) << 2);
}

namespace {
// The bounding cube of N positions and the key of a point in it.
struct Cube {
  double lo[3] = {0, 0, 0}, scale = 0.0;
  explicit Cube(std::span<const double> p) {
    const std::size_t n = p.size() / 3;
    if (n == 0) return;
    double hi[3] = {p[0], p[1], p[2]};
    for (int d = 0; d < 3; ++d) lo[d] = p[static_cast<std::size_t>(d)];
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], p[3 * i + d]);
        hi[d] = std::max(hi[d], p[3 * i + d]);
      }
    const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    scale = extent > 0 ? (double((1u << 21) - 1)) / extent : 0.0;
  }
  std::uint64_t key(const double* x) const {
    std::uint32_t c[3];
    for (int d = 0; d < 3; ++d) c[d] = static_cast<std::uint32_t>((x[d] - lo[d]) * scale);
    return morton_encode(c[0], c[1], c[2]);
  }
};
}  // namespace

std::vector<std::uint64_t> morton_keys(std::span<const double> p) {
  const std::size_t n = p.size() / 3;
  std::vector<std::uint64_t> keys(n);
  const Cube cube(p);
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::size_t i = 0; i < n; ++i) keys[i] = cube.key(&p[3 * i]);
  return keys;
}

void morton_keys(std::span<const double> p, std::span<const std::uint32_t> order, std::span<std::uint64_t> out) {
  const std::size_t n = order.size();
  const Cube cube(p);
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::size_t k = 0; k < n; ++k) out[k] = cube.key(&p[3 * static_cast<std::size_t>(order[k])]);
}

std::vector<std::uint32_t> morton_order(std::span<const double> p) {
  auto keys = morton_keys(p);
  std::vector<std::uint32_t> order(keys.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  return order;
}

}  // namespace rubble::sfc
