// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/neighbours.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rubble::hydro {

template <class F>
void CellList::sort_into_cells(std::size_t n, std::size_t ncell, F&& cell_of) {
  cell_start_.assign(ncell + 1, 0);
  order_.resize(n);
  const auto T = static_cast<std::size_t>(n > 32768 && !omp_in_parallel() ? omp_get_max_threads() : 1);
  if (T == 1) {
    // count, prefix sum, place with the starts as fill pointers, shift back
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of(i) + 1];
    for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
    for (std::size_t i = 0; i < n; ++i) order_[cell_start_[cell_of(i)]++] = static_cast<std::uint32_t>(i);
    for (std::size_t c = ncell; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
    cell_start_[0] = 0;
    return;
  }
  // thread t of the team's T counts [n t / T, n (t + 1) / T) into its row,
  // the rows become fill pointers (cell by cell: earlier threads' particles
  // first), each thread places its range in order: the serial order
  std::vector<std::uint32_t> fill, cell(n);
#pragma omp parallel num_threads(static_cast <int>(T))
  {
    const auto team = static_cast<std::size_t>(omp_get_num_threads());  // what the runtime gave
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    fill.assign(team * ncell, 0);
    const std::size_t a = n * t / team, b = n * (t + 1) / team;
    std::uint32_t* row = &fill[t * ncell];
    for (std::size_t i = a; i < b; ++i) {
      const auto c = static_cast<std::uint32_t>(cell_of(i));
      cell[i] = c;
      ++row[c];
    }
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < ncell; ++c) {
      std::uint32_t total = 0;
      for (std::size_t u = 0; u < team; ++u) total += fill[u * ncell + c];
      cell_start_[c + 1] = total;
    }
#pragma omp single
    for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < ncell; ++c) {
      std::uint32_t at = cell_start_[c];
      for (std::size_t u = 0; u < team; ++u) {
        const std::uint32_t k = fill[u * ncell + c];
        fill[u * ncell + c] = at;
        at += k;
      }
    }
    for (std::size_t i = a; i < b; ++i) order_[row[cell[i]]++] = static_cast<std::uint32_t>(i);
  }
}

void CellList::build(std::span<const double> positions, std::span<const double> support, const PeriodicBox& box,
                     double scale) {
  const double* base = positions.data();
  build_impl(PositionView{base, base + 1, base + 2, 3}, support, box, scale);
}

void CellList::build(const double* x, const double* y, const double* z, std::span<const double> support,
                     const PeriodicBox& box, double scale) {
  build_impl(PositionView{x, y, z, 1}, support, box, scale);
}

void CellList::build_impl(const PositionView& p, std::span<const double> support, const PeriodicBox& box,
                          double scale) {
  p_ = p;
  H_ = support;
  scale_ = scale;
  box_ = box;
  std::size_t n = support.size();
  levels_.clear();
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, Hmax = 0.0, Hmin = 0.0;
  if (n > 0) {
    for (int d = 0; d < 3; ++d) lo[d] = hi[d] = p(0, d);
    Hmin = scale * support[0];
#pragma omp parallel for schedule(static) reduction(min : lo[:3], Hmin) reduction(max : hi[:3], Hmax) if (n > 32768)
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], p(i, d));
        hi[d] = std::max(hi[d], p(i, d));
      }
      Hmax = std::max(Hmax, scale * support[i]);
      Hmin = std::min(Hmin, scale * support[i]);
    }
  }
  if (!box.any() && Hmin > 0.0 && build_levels(p, support, scale, Hmin)) return;
  for (int d = 0; d < 3; ++d)
    if (box.periodic[d]) {
      if (box.length(d) < 3.0 * Hmax)
        throw std::invalid_argument("periodic axis " + std::to_string(d) + ": period " + std::to_string(box.length(d)) +
                                    " is less than three support radii (" + std::to_string(3.0 * Hmax) +
                                    "); enlarge the box or reduce the smoothing length");
      lo[d] = box.lo[d];
      hi[d] = box.hi[d];
    }
  // Cell edge >= the largest support radius / reach (the stencil spans reach
  // cells each way: half-radius cells test about 0.58 of the candidates of
  // full-radius ones); grown if the grid would have far more cells than
  // particles (a sparse cloud of fragments), which keeps the memory O(N) and
  // the search correct. Periodic grids keep reach 1.
  reach_ = box.any() ? 1 : 2;
  cell_ = Hmax > 0 ? Hmax / reach_ : 1.0;
  double ext[3];
  for (int d = 0; d < 3; ++d) ext[d] = std::max(hi[d] - lo[d], 0.0);
  const double max_cells = 2.0 * static_cast<double>(n) + 64.0;
  for (;;) {
    double cells = 1.0;
    for (int d = 0; d < 3; ++d) cells *= std::floor(ext[d] / cell_) + 1.0;
    if (cells <= max_cells) break;
    cell_ *= std::cbrt(cells / max_cells) * 1.0001;
  }
  int dims[3];
  for (int d = 0; d < 3; ++d) {
    dims[d] = static_cast<int>(std::floor(ext[d] / cell_)) + 1;
    if (box.periodic[d]) {
      // Whole cells tile the period, each at least one support radius wide; at
      // least three so that the 27-cell stencil never visits a cell twice.
      dims[d] = std::max(3, static_cast<int>(std::floor(box.length(d) / cell_)));
    }
  }
  // Grid axes: the slowest (slabs are cut along it) is the spatial axis with
  // the most cells, so that a long tube or a flat target still has many slabs.
  const int slow = dims[2] >= dims[1] && dims[2] >= dims[0] ? 2 : (dims[1] >= dims[0] ? 1 : 0);
  for (int g = 0, d = 0; d < 3; ++d)
    if (d != slow) ax_[g++] = d;
  ax_[2] = slow;
  for (int g = 0; g < 3; ++g) {
    const int d = ax_[g];
    origin_[g] = lo[d];
    dims_[g] = dims[d];
    periodic_[g] = box.periodic[d];
    inv_cell_[g] = box.periodic[d] ? dims_[g] / box.length(d) : 1.0 / cell_;
  }
  std::size_t ncell = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  sort_into_cells(n, ncell, [&](std::size_t i) { return cell_index(p(i, 0), p(i, 1), p(i, 2)); });
  // Slabs of reach z-planes each (the last may be thinner); with periodic z an
  // even number of them (the last takes two planes when the count is odd),
  // see slabs().
  const std::size_t plane = static_cast<std::size_t>(dims_[0]) * dims_[1];
  const std::size_t thick = static_cast<std::size_t>(reach_);
  std::size_t slabs = (static_cast<std::size_t>(dims_[2]) + thick - 1) / thick;
  if (periodic_[2] && slabs % 2 == 1 && slabs > 1) --slabs;
  slab_start_.resize(slabs + 1);
  for (std::size_t s = 0; s < slabs; ++s) slab_start_[s] = cell_start_[s * thick * plane];
  slab_start_[slabs] = static_cast<std::uint32_t>(n);
  copy_in_cell_order(p, support, scale);
}

int CellList::level_of(double H) const {
  const int b = std::ilogb(H * inv_hmin_);  // floor(log2(H / Hmin))
  return b < 0 ? 0 : (b >= max_levels ? max_levels - 1 : b);
}

bool CellList::build_levels(const PositionView& p, std::span<const double> support, double scale, double Hmin) {
  const std::size_t n = support.size();
  inv_hmin_ = 1.0 / Hmin;
  std::size_t hist[max_levels] = {};
#pragma omp parallel for schedule(static) reduction(+ : hist[:max_levels]) if (n > 32768)
  for (std::size_t i = 0; i < n; ++i) ++hist[level_of(scale * support[i])];
  int median = 0, top = 0;
  for (std::size_t below = hist[0]; 2 * below < n; below += hist[++median]) {}
  for (int b = 0; b < max_levels; ++b)
    if (hist[b] > 0) top = b;
  // One grid unless the largest H's level lies two or more above the
  // median's (the largest H over about 2 to 4 times the median).
  if (top < median + 2) return false;
  levels_.assign(static_cast<std::size_t>(top) + 1, Level{});
  for (std::size_t i = 0; i < n; ++i) {
    Level& L = levels_[static_cast<std::size_t>(level_of(scale * support[i]))];
    for (int d = 0; d < 3; ++d) {
      const double x = p(i, d);
      if (L.count == 0 || x < L.lo[d]) L.lo[d] = x;
      if (L.count == 0 || x > L.hi[d]) L.hi[d] = x;
    }
    L.Hmax = std::max(L.Hmax, scale * support[i]);
    ++L.count;
  }
  // Each level's grid: cell edge half its largest H (grown, as for one grid,
  // if that would give far more cells than its particles).
  std::size_t ncell = 0;
  cell_ = 0.0;
  for (Level& L : levels_) {
    L.first_cell = ncell;
    if (L.count == 0) continue;
    double cell = L.Hmax / 2.0;
    const double max_cells = 2.0 * static_cast<double>(L.count) + 64.0;
    for (;;) {
      double cells = 1.0;
      for (int d = 0; d < 3; ++d) cells *= std::floor((L.hi[d] - L.lo[d]) / cell) + 1.0;
      if (cells <= max_cells) break;
      cell *= std::cbrt(cells / max_cells) * 1.0001;
    }
    if (cell_ == 0.0) cell_ = cell;
    for (int d = 0; d < 3; ++d) {
      L.origin[d] = L.lo[d];
      L.inv_cell[d] = 1.0 / cell;
      L.dims[d] = static_cast<int>(std::floor((L.hi[d] - L.lo[d]) / cell)) + 1;
    }
    ncell += static_cast<std::size_t>(L.dims[0]) * L.dims[1] * L.dims[2];
  }
  auto cell_of = [&](std::size_t i) {
    return levels_[static_cast<std::size_t>(level_of(scale * support[i]))].cell_of(p(i, 0), p(i, 1), p(i, 2));
  };
  sort_into_cells(n, ncell, cell_of);
  slab_start_ = {0, static_cast<std::uint32_t>(n)};  // no half lists: one slab
  copy_in_cell_order(p, support, scale);
  return true;
}

std::size_t CellList::gather_levels(std::size_t k0, NeighbourList& out) const {
  std::size_t m = 0;
  scan_levels(px_[k0], py_[k0], pz_[k0], pH_[k0], [&](std::uint32_t k, double dx, double dy, double dz, double r2) {
    if (k == k0) return;
    if (m == out.j.size()) out.grow(2 * m + 128);
    out.j[m] = order_[k], out.dx[m] = dx, out.dy[m] = dy, out.dz[m] = dz, out.r2[m] = r2;
    ++m;
  });
  return m;
}

void CellList::copy_in_cell_order(const PositionView& p, std::span<const double> support, double scale) {
  const std::size_t n = support.size();
  px_.resize(n);
  py_.resize(n);
  pz_.resize(n);
  pH_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) {
    std::uint32_t i = order_[k];
    px_[k] = p(i, 0);
    py_[k] = p(i, 1);
    pz_[k] = p(i, 2);
    pH_[k] = scale * support[i];
  }
}

std::vector<std::vector<std::uint32_t>> brute_force_neighbours(std::span<const double> x, std::span<const double> H,
                                                               const PeriodicBox& box) {
  auto image = [&](double v, int d) {
    if (!box.periodic[d]) return v;
    double L = box.length(d);
    return v - L * std::round(v / L);
  };
  std::size_t n = H.size();
  std::vector<std::vector<std::uint32_t>> out(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      double dx = image(x[3 * i] - x[3 * j], 0), dy = image(x[3 * i + 1] - x[3 * j + 1], 1),
             dz = image(x[3 * i + 2] - x[3 * j + 2], 2);
      double h = std::max(H[i], H[j]);
      if (dx * dx + dy * dy + dz * dz < h * h) out[i].push_back(static_cast<std::uint32_t>(j));
    }
  return out;
}

}  // namespace rubble::hydro
