// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/lattice.hpp"

#include <cmath>

namespace rubble::hydro {

std::vector<Point> cubic_lattice(const Point& lo, const Point& hi, double dx) {
  std::vector<Point> pts;
  int n[3];
  for (int d = 0; d < 3; ++d) n[d] = static_cast<int>(std::floor((hi[d] - lo[d]) / dx + 1e-9));
  pts.reserve(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        pts.push_back({lo[0] + (i + 0.5) * dx, lo[1] + (j + 0.5) * dx, lo[2] + (k + 0.5) * dx});
  return pts;
}

std::vector<Point> hcp_lattice(const Point& lo, const Point& hi, double a) {
  // Layers A, B alternate; within a layer a triangular grid.
  const double dy = a * std::sqrt(3.0) / 2.0, dz = a * std::sqrt(2.0 / 3.0);
  std::vector<Point> pts;
  for (int k = 0;; ++k) {
    double z = lo[2] + (k + 0.5) * dz;
    if (z >= hi[2]) break;
    for (int j = 0;; ++j) {
      double y = lo[1] + (j + 0.5) * dy + (k % 2 ? a / (2.0 * std::sqrt(3.0)) : 0.0);
      if (y >= hi[1]) break;
      for (int i = 0;; ++i) {
        double x = lo[0] + (i + 0.5) * a + (j % 2 ? 0.5 * a : 0.0) + (k % 2 ? 0.5 * a : 0.0);
        if (x >= hi[0]) break;
        pts.push_back({x, y, z});
      }
    }
  }
  return pts;
}

double cubic_volume(double dx) { return dx * dx * dx; }
double hcp_volume(double a) { return a * a * a / std::sqrt(2.0); }

}  // namespace rubble::hydro
