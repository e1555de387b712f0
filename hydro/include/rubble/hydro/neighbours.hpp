// SPDX-License-Identifier: GPL-3.0-or-later
// Neighbour search on a linked-cell grid, O(N), for variable smoothing
// lengths: j is a neighbour of i when |x_i - x_j| < max(H_i, H_j) (H = support
// radius), the symmetric gather-scatter criterion, so that every pair term is
// seen from both particles. The grid's cell edge is at least half the largest
// H (the largest H with periodic axes), so the 5^3 (3^3) cells around a
// particle hold all its neighbours. Where H spreads widely (the largest H's
// level, floor(log2(H/H_min)), two or more above the median's: a blast's hot
// core, ejecta), one grid sized by the largest H would put thousands of
// candidates around each small particle; the particles are then split into
// levels by H (factors of 2), each with its own grid sized by its own largest
// H, and a particle searches every level within max(H_i, that level's
// largest H).
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

namespace rubble::hydro {

/// Periodic boundaries: along each periodic axis the domain is [lo, hi) and
/// distances use the nearest image. The period must be at least three times
/// the largest support radius.
struct PeriodicBox {
  bool periodic[3] = {false, false, false};
  double lo[3] = {0, 0, 0};
  double hi[3] = {0, 0, 0};
  bool any() const { return periodic[0] || periodic[1] || periodic[2]; }
  double length(int d) const { return hi[d] - lo[d]; }
};

/// Positions are read through strided views: x of particle i is
/// x[i * stride] (stride 3 for N×3 arrays, 1 for separate coordinate arrays).
struct PositionView {
  const double* x;
  const double* y;
  const double* z;
  std::size_t stride;
  double operator()(std::size_t i, int d) const { return (d == 0 ? x : d == 1 ? y : z)[i * stride]; }
};

/// One particle's neighbours, structure of arrays (a per-thread scratch
/// buffer: it grows to the largest neighbour count seen and is then reused;
/// CellList::gather returns how many entries are valid).
struct NeighbourList {
  std::vector<std::uint32_t> j;
  std::vector<double> dx, dy, dz, r2;
  void grow(std::size_t capacity) {
    for (auto* v : {&dx, &dy, &dz, &r2}) v->resize(capacity);
    j.resize(capacity);
  }
};

class CellList {
 public:
  /// Builds the grid. positions: N×3 row-major; support: N support radii
  /// (times scale: smoothing lengths with scale 2). Both must stay alive and
  /// unchanged while the list is used.
  void build(std::span<const double> positions, std::span<const double> support, const PeriodicBox& box = {},
             double scale = 1.0);
  /// The same for separate coordinate arrays (structure of arrays).
  void build(const double* x, const double* y, const double* z, std::span<const double> support,
             const PeriodicBox& box = {}, double scale = 1.0);

  /// Calls f(j, dx, dy, dz, r2) for every neighbour j != i, with dx = x_i - x_j.
  template <class F>
  void for_each_neighbour(std::size_t i, F&& f) const;

  // Half lists, for pair loops that compute each pair once. Particles are
  // numbered in cell order (k = 0 .. N-1, particle(k) is the index; the
  // grid's slowest axis is the spatial axis with the most cells). Each pair
  // belongs to one of its two particles: the one whose half-shell of cells
  // (offset lexicographically positive, slowest axis first, or the same cell
  // and a larger k) holds the other.
  std::uint32_t particle(std::size_t k) const { return order_[k]; }
  /// Writes the neighbours j of particle(k) to out and returns their number:
  /// with half, only those that belong to it (each pair is in exactly one of
  /// its particles' half lists), otherwise all. A pair loop over the list
  /// keeps its sums in registers, which a loop body called per neighbour
  /// cannot. Half lists exist only on a single grid (half_lists()).
  std::size_t gather(std::size_t k, NeighbourList& out, bool half) const;
  /// Whether gather(k, out, true) is available: one grid for all particles
  /// (with levels, a large particle's list reaches far across the grid of
  /// the small ones, so the slabs could not keep threads apart).
  bool half_lists() const { return levels_.empty(); }
  /// The number of smoothing-length levels (1: a single grid).
  std::size_t levels() const { return levels_.empty() ? 1 : levels_.size(); }
  /// Slabs: bands of whole planes of cells across the slowest grid axis, slab
  /// s holding cell positions [slab_begin(s), slab_begin(s + 1)). A half list
  /// reaches only its own slab and the next (along a periodic axis the last
  /// slab also reaches the first, and the number of slabs is even), so the even slabs can be processed
  /// concurrently, then the odd ones, without two threads writing to one
  /// particle.
  std::size_t slabs() const { return slab_start_.empty() ? 0 : slab_start_.size() - 1; }
  std::size_t slab_begin(std::size_t s) const { return slab_start_[s]; }
  /// The number of particles in the fullest slab.
  std::size_t largest_slab() const {
    std::size_t m = 0;
    for (std::size_t s = 0; s + 1 < slab_start_.size(); ++s)
      m = std::max<std::size_t>(m, slab_start_[s + 1] - slab_start_[s]);
    return m;
  }
  /// Whether the last slab's half lists reach the first (periodic slab axis).
  bool slabs_wrap() const { return periodic_[2] && slabs() > 1; }

  std::size_t cells() const { return cell_start_.empty() ? 0 : cell_start_.size() - 1; }
  double cell_size() const { return cell_; }

 private:
  void build_impl(const PositionView& p, std::span<const double> support, const PeriodicBox& box, double scale);
  /// Distance test of (x, y, z, Hi) against cell positions [begin, end), calls
  /// f(k, dx, dy, dz, r2) for each hit in increasing k.
  template <class F>
  void scan(std::uint32_t begin, std::uint32_t end, double x, double y, double z, double Hi, F&& f) const;
  /// Periodic grids: calls f(k, dx, dy, dz, r2) for the neighbours of the
  /// particle at cell position k0 (nearest images), over all 27 cells or only
  /// the half-shell.
  template <class F>
  void scan_periodic(std::size_t k0, bool half, F&& f) const;
  /// Levels: calls f(k, dx, dy, dz, r2) for every particle k (itself
  /// included) within max(Hi, H_k) of (x, y, z), level by level.
  template <class F>
  void scan_levels(double x, double y, double z, double Hi, F&& f) const;
  /// gather's full list with levels (out of line: inlined, it kept the
  /// compiler from inlining the single grid's scans into gather).
  std::size_t gather_levels(std::size_t k0, NeighbourList& out) const;
  /// A level's grid: its own cells (first_cell .. in cell_start_), spatial
  /// axes in order (x fastest), cell edge half its largest H.
  struct Level {
    double origin[3] = {0, 0, 0}, inv_cell[3] = {0, 0, 0}, lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    double Hmax = 0.0;
    int dims[3] = {1, 1, 1};
    std::size_t first_cell = 0, count = 0;
    std::size_t cell_of(double x, double y, double z) const;
  };
  static constexpr int max_levels = 12;
  int level_of(double H) const;
  bool build_levels(const PositionView& p, std::span<const double> support, double scale, double Hmin);
  void copy_in_cell_order(const PositionView& p, std::span<const double> support, double scale);
  /// Fills cell_start_ and order_ for ncell cells, cell_of(i) the cell of
  /// particle i: a counting sort, particles of a cell in index order (on
  /// several threads each counts and places a contiguous range, with the
  /// same result).
  template <class F>
  void sort_into_cells(std::size_t n, std::size_t ncell, F&& cell_of);
  std::vector<Level> levels_;  // empty: one grid (the members below)
  double inv_hmin_ = 0.0;
  PositionView p_{nullptr, nullptr, nullptr, 1};
  std::span<const double> H_;
  double scale_ = 1.0;
  PeriodicBox box_;
  double cell_ = 0.0, inv_cell_[3] = {0, 0, 0};
  // Grid axes g = 0 (fastest in cell order) .. 2 (slowest) are the spatial
  // axes ax_[g]; origin_, dims_, inv_cell_ and periodic_ are per grid axis.
  int ax_[3] = {0, 1, 2};
  bool periodic_[3] = {false, false, false};
  double origin_[3] = {0, 0, 0};
  int dims_[3] = {0, 0, 0};
  int reach_ = 1;                          // the stencil spans reach_ cells each way (cell edge >= H_max / reach_)
  std::vector<std::uint32_t> cell_start_;  // CSR: particles of cell c are order_[cell_start_[c] .. cell_start_[c+1])
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> slab_start_;
  // Positions and support radii copied in cell order, so that the distance
  // test runs over contiguous memory (and vectorises).
  std::vector<double> px_, py_, pz_, pH_;
  int coord(double x, int d) const;
  /// The grid coordinates of a spatial point.
  void cell_coords(double x, double y, double z, int& c0, int& c1, int& c2) const {
    const double q[3] = {x, y, z};
    c0 = coord(q[ax_[0]], 0), c1 = coord(q[ax_[1]], 1), c2 = coord(q[ax_[2]], 2);
  }
  std::size_t cell_index(double x, double y, double z) const {
    int c0, c1, c2;
    cell_coords(x, y, z, c0, c1, c2);
    return (static_cast<std::size_t>(c2) * dims_[1] + c1) * dims_[0] + c0;
  }
};

/// Reference O(N^2) search with the same criterion, for tests.
std::vector<std::vector<std::uint32_t>> brute_force_neighbours(std::span<const double> positions,
                                                               std::span<const double> support,
                                                               const PeriodicBox& box = {});

// ------------------------------------------------------------------ inline

inline int CellList::coord(double x, int d) const {
  int c = static_cast<int>((x - origin_[d]) * inv_cell_[d]);
  return c < 0 ? 0 : (c >= dims_[d] ? dims_[d] - 1 : c);
}

template <class F>
void CellList::scan(std::uint32_t begin, std::uint32_t end, double xi, double yi, double zi, double Hi, F&& f) const {
  const double *px = px_.data(), *py = py_.data(), *pz = pz_.data(), *pH = pH_.data();
  for (std::uint32_t k0 = begin; k0 < end; k0 += 64) {
    const std::uint32_t len = end - k0 < 64 ? end - k0 : 64;
    const double *qx = px + k0, *qy = py + k0, *qz = pz + k0, *qH = pH + k0;
    double r2s[64], gap[64];
    for (std::uint32_t k = 0; k < len; ++k) {  // distance test, vectorised (doubles only)
      const double dx = xi - qx[k], dy = yi - qy[k], dz = zi - qz[k];
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double H = Hi > qH[k] ? Hi : qH[k];
      r2s[k] = r2;
      gap[k] = r2 - H * H;
    }
    // Branch-free compaction of the hits: about one candidate in six is a
    // neighbour, a branch per candidate would mispredict often.
    std::uint8_t sel[64];
    std::uint32_t m = 0;
    for (std::uint32_t k = 0; k < len; ++k) {
      sel[m] = static_cast<std::uint8_t>(k);
      m += gap[k] < 0.0 ? 1u : 0u;
    }
    for (std::uint32_t s = 0; s < m; ++s) {
      const std::uint32_t k = sel[s];
      f(k0 + k, xi - qx[k], yi - qy[k], zi - qz[k], r2s[k]);
    }
  }
}

template <class F>
void CellList::scan_periodic(std::size_t k0, bool half, F&& f) const {
  const double xi = px_[k0], yi = py_[k0], zi = pz_[k0], Hi = pH_[k0];
  int cx, cy, cz;  // grid axes 0, 1, 2
  cell_coords(xi, yi, zi, cx, cy, cz);
  const double L[3] = {box_.length(0), box_.length(1), box_.length(2)};
  auto wrap = [&](int k, int d, bool& skip) {
    skip = false;
    if (k >= 0 && k < dims_[d]) return k;
    if (!periodic_[d]) {
      skip = true;
      return 0;
    }
    return k < 0 ? k + dims_[d] : k - dims_[d];
  };
  auto image = [&](double v, int d) {
    if (!box_.periodic[d]) return v;
    if (v > 0.5 * L[d]) return v - L[d];
    if (v < -0.5 * L[d]) return v + L[d];
    return v;
  };
  for (int oz = half ? 0 : -1; oz <= 1; ++oz) {
    bool sz;
    int kz = wrap(cz + oz, 2, sz);
    if (sz) continue;
    for (int oy = half && oz == 0 ? 0 : -1; oy <= 1; ++oy) {
      bool sy;
      int ky = wrap(cy + oy, 1, sy);
      if (sy) continue;
      for (int ox = half && oz == 0 && oy == 0 ? 0 : -1; ox <= 1; ++ox) {
        bool sx;
        int kx = wrap(cx + ox, 0, sx);
        if (sx) continue;
        std::size_t c = (static_cast<std::size_t>(kz) * dims_[1] + ky) * dims_[0] + kx;
        const bool own = oz == 0 && oy == 0 && ox == 0;
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          if (k == k0 || (own && half && k < k0)) continue;
          double dx = image(xi - px_[k], 0), dy = image(yi - py_[k], 1), dz = image(zi - pz_[k], 2);
          double r2 = dx * dx + dy * dy + dz * dz;
          double H = Hi > pH_[k] ? Hi : pH_[k];
          if (r2 < H * H) f(k, dx, dy, dz, r2);
        }
      }
    }
  }
}

inline std::size_t CellList::Level::cell_of(double x, double y, double z) const {
  const double q[3] = {x, y, z};
  std::size_t c[3];
  for (int d = 0; d < 3; ++d) {
    const int k = static_cast<int>((q[d] - origin[d]) * inv_cell[d]);
    c[d] = static_cast<std::size_t>(k < 0 ? 0 : (k >= dims[d] ? dims[d] - 1 : k));
  }
  return first_cell + (c[2] * static_cast<std::size_t>(dims[1]) + c[1]) * static_cast<std::size_t>(dims[0]) + c[0];
}

template <class F>
void CellList::scan_levels(double xi, double yi, double zi, double Hi, F&& f) const {
  const double q[3] = {xi, yi, zi};
  for (const Level& L : levels_) {
    if (L.count == 0) continue;
    const double R = Hi > L.Hmax ? Hi : L.Hmax;
    int c0[3], c1[3];
    bool apart = false;
    for (int d = 0; d < 3 && !apart; ++d) {
      // The cells overlapping [q - R, q + R] (none if the level's particles lie beyond).
      apart = q[d] + R < L.lo[d] || q[d] - R > L.hi[d];
      const double a = (q[d] - R - L.origin[d]) * L.inv_cell[d], b = (q[d] + R - L.origin[d]) * L.inv_cell[d];
      c0[d] = a <= 0.0 ? 0 : std::min(static_cast<int>(a), L.dims[d] - 1);
      c1[d] = b <= 0.0 ? 0 : std::min(static_cast<int>(b), L.dims[d] - 1);
    }
    if (apart) continue;
    for (int kz = c0[2]; kz <= c1[2]; ++kz)
      for (int ky = c0[1]; ky <= c1[1]; ++ky) {
        const std::size_t row = L.first_cell + (static_cast<std::size_t>(kz) * L.dims[1] + ky) * L.dims[0];
        scan(cell_start_[row + c0[0]], cell_start_[row + c1[0] + 1], xi, yi, zi, Hi, f);
      }
  }
}

template <class F>
void CellList::for_each_neighbour(std::size_t i, F&& f) const {
  if (box_.any()) {
    // The cell position of i: its cell's range holds it.
    std::size_t k0 = cell_start_[cell_index(p_(i, 0), p_(i, 1), p_(i, 2))];
    while (order_[k0] != i) ++k0;
    scan_periodic(k0, false,
                  [&](std::uint32_t k, double dx, double dy, double dz, double r2) { f(order_[k], dx, dy, dz, r2); });
    return;
  }
  const double xi = p_(i, 0), yi = p_(i, 1), zi = p_(i, 2), Hi = scale_ * H_[i];
  if (!levels_.empty()) {
    scan_levels(xi, yi, zi, Hi, [&](std::uint32_t k, double dx, double dy, double dz, double r2) {
      const std::uint32_t j = order_[k];
      if (j != i) f(j, dx, dy, dz, r2);
    });
    return;
  }
  const int r = reach_;
  int cx, cy, cz;  // grid axes 0, 1, 2
  cell_coords(xi, yi, zi, cx, cy, cz);
  const int kx0 = std::max(cx - r, 0), kx1 = std::min(cx + r, dims_[0] - 1);
  for (int kz = std::max(cz - r, 0); kz <= std::min(cz + r, dims_[2] - 1); ++kz)
    for (int ky = std::max(cy - r, 0); ky <= std::min(cy + r, dims_[1] - 1); ++ky) {
      // The cells along x of a row are contiguous in cell order.
      const std::size_t row = (static_cast<std::size_t>(kz) * dims_[1] + ky) * dims_[0];
      scan(cell_start_[row + kx0], cell_start_[row + kx1 + 1], xi, yi, zi, Hi,
           [&](std::uint32_t k, double dx, double dy, double dz, double r2) {
             const std::uint32_t j = order_[k];
             if (j != i) f(j, dx, dy, dz, r2);
           });
    }
}

inline std::size_t CellList::gather(std::size_t k0, NeighbourList& out, bool half) const {
  std::size_t m = 0, cap = out.j.size();
  std::uint32_t* J = out.j.data();
  double *X = out.dx.data(), *Y = out.dy.data(), *Z = out.dz.data(), *R = out.r2.data();
  auto emit = [&](std::uint32_t k, double dx, double dy, double dz, double r2) {
    if (m == cap) {
      out.grow(cap = 2 * cap + 128);
      J = out.j.data(), X = out.dx.data(), Y = out.dy.data(), Z = out.dz.data(), R = out.r2.data();
    }
    J[m] = order_[k], X[m] = dx, Y[m] = dy, Z[m] = dz, R[m] = r2;
    ++m;
  };
  if (box_.any()) {
    scan_periodic(k0, half, emit);
  } else if (!levels_.empty()) {
    if (half) throw std::logic_error("CellList::gather: no half lists with smoothing-length levels");
    return gather_levels(k0, out);
  } else {
    const double xi = px_[k0], yi = py_[k0], zi = pz_[k0], Hi = pH_[k0];
    int cx, cy, cz;  // grid axes 0, 1, 2
    cell_coords(xi, yi, zi, cx, cy, cz);
    const int r = reach_, kx0 = std::max(cx - r, 0), kx1 = std::min(cx + r, dims_[0] - 1);
    for (int kz = half ? cz : std::max(cz - r, 0); kz <= std::min(cz + r, dims_[2] - 1); ++kz)
      for (int ky = half && kz == cz ? cy : std::max(cy - r, 0); ky <= std::min(cy + r, dims_[1] - 1); ++ky) {
        const std::size_t row = (static_cast<std::size_t>(kz) * dims_[1] + ky) * dims_[0];
        const std::uint32_t begin = cell_start_[row + kx0], end = cell_start_[row + kx1 + 1];
        if (kz == cz && ky == cy) {
          // The particle's own row: with half, only what follows it in cell
          // order; otherwise all but itself.
          if (!half) scan(begin, static_cast<std::uint32_t>(k0), xi, yi, zi, Hi, emit);
          scan(static_cast<std::uint32_t>(k0 + 1), end, xi, yi, zi, Hi, emit);
        } else {
          scan(begin, end, xi, yi, zi, Hi, emit);
        }
      }
  }
  return m;
}

}  // namespace rubble::hydro
