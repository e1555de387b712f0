// SPDX-License-Identifier: GPL-3.0-or-later
// Lattices that fill shapes with particles: cubic and hexagonal close packed.
#pragma once

#include <array>
#include <vector>

namespace rubble::hydro {

using Point = std::array<double, 3>;

/// Points (i + 1/2) dx from lo, inside [lo, hi) on each axis.
std::vector<Point> cubic_lattice(const Point& lo, const Point& hi, double spacing);

/// Hexagonal close packing with nearest-neighbour distance `spacing`, inside [lo, hi).
std::vector<Point> hcp_lattice(const Point& lo, const Point& hi, double spacing);

/// Volume per particle of each lattice (dx^3 for cubic, dx^3/sqrt(2) for hcp).
double cubic_volume(double spacing);
double hcp_volume(double spacing);

}  // namespace rubble::hydro
