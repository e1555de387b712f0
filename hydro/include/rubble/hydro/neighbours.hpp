// SPDX-License-Identifier: GPL-3.0-or-later
// Neighbour search on a linked-cell grid, O(N), for variable smoothing
// lengths: j is a neighbour of i when |x_i - x_j| < max(H_i, H_j) (H = support
// radius), the symmetric gather-scatter criterion, so that every pair term is
// seen from both particles. The grid's cell edge is at least the largest H,
// so the 27 cells around a particle hold all its neighbours.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace rubble::hydro {

class CellList {
 public:
  /// Builds the grid. positions: N×3 row-major; support: N support radii.
  /// Both must stay alive and unchanged while the list is used.
  void build(std::span<const double> positions, std::span<const double> support);

  /// Calls f(j, dx, dy, dz, r2) for every neighbour j != i, with dx = x_i - x_j.
  template <class F>
  void for_each_neighbour(std::size_t i, F&& f) const;

  std::size_t cells() const { return cell_start_.empty() ? 0 : cell_start_.size() - 1; }
  double cell_size() const { return cell_; }

 private:
  std::span<const double> x_, H_;
  double cell_ = 0.0, inv_cell_ = 0.0;
  double origin_[3] = {0, 0, 0};
  int dims_[3] = {0, 0, 0};
  std::vector<std::uint32_t> cell_start_;  // CSR: particles of cell c are order_[cell_start_[c] .. cell_start_[c+1])
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> cell_of_;
  int coord(double x, int d) const;
};

/// Reference O(N^2) search with the same criterion, for tests.
std::vector<std::vector<std::uint32_t>> brute_force_neighbours(std::span<const double> positions,
                                                               std::span<const double> support);

// ------------------------------------------------------------------ inline

inline int CellList::coord(double x, int d) const {
  int c = static_cast<int>((x - origin_[d]) * inv_cell_);
  return c < 0 ? 0 : (c >= dims_[d] ? dims_[d] - 1 : c);
}

template <class F>
void CellList::for_each_neighbour(std::size_t i, F&& f) const {
  const double xi = x_[3 * i], yi = x_[3 * i + 1], zi = x_[3 * i + 2], Hi = H_[i];
  const int cx = coord(xi, 0), cy = coord(yi, 1), cz = coord(zi, 2);
  for (int kz = cz > 0 ? cz - 1 : 0; kz <= (cz + 1 < dims_[2] ? cz + 1 : cz); ++kz)
    for (int ky = cy > 0 ? cy - 1 : 0; ky <= (cy + 1 < dims_[1] ? cy + 1 : cy); ++ky)
      for (int kx = cx > 0 ? cx - 1 : 0; kx <= (cx + 1 < dims_[0] ? cx + 1 : cx); ++kx) {
        std::size_t c = (static_cast<std::size_t>(kz) * dims_[1] + ky) * dims_[0] + kx;
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          std::uint32_t j = order_[k];
          if (j == i) continue;
          double dx = xi - x_[3 * j], dy = yi - x_[3 * j + 1], dz = zi - x_[3 * j + 2];
          double r2 = dx * dx + dy * dy + dz * dz;
          double H = Hi > H_[j] ? Hi : H_[j];
          if (r2 < H * H) f(j, dx, dy, dz, r2);
        }
      }
}

}  // namespace rubble::hydro
