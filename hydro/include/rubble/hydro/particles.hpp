// SPDX-License-Identifier: GPL-3.0-or-later
// SPH particles in structure-of-arrays form. The evolved variables live in
// one buffer, one block of N values per variable (x..., y..., z..., vx...,
// ..., h...), so that an integrator (leapfrog, or SUNDIALS through an
// N_Vector) can wrap it without copies and the derivative routines can work
// on any buffer of the same layout.
#pragma once

#include <cstdint>
#include <vector>

namespace rubble::hydro {

/// The evolved variables, in buffer order.
enum Var : int { X = 0, Y, Z, VX, VY, VZ, RHO, U, H, NVAR };
const char* var_name(int v);

struct Particles {
  std::size_t n = 0;
  std::vector<double> state;  ///< NVAR * n evolved values
  std::vector<double> mass;
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> material, body;

  void resize(std::size_t count);
  double* var(int v) { return state.data() + static_cast<std::size_t>(v) * n; }
  const double* var(int v) const { return state.data() + static_cast<std::size_t>(v) * n; }
  /// Reorders every array so that new index k holds old particle order[k].
  void reorder(const std::vector<std::uint32_t>& order);
  /// Sorts the particles along the Morton curve (neighbours near in memory).
  void sort_along_curve();
  /// The Morton order of the current positions (apply it with reorder).
  std::vector<std::uint32_t> curve_order() const;
};

/// Conserved totals of a state (deterministic: summed in index order).
struct Totals {
  double mass = 0.0;
  double momentum[3] = {0, 0, 0};
  double angular_momentum[3] = {0, 0, 0};
  double kinetic_energy = 0.0;
  double internal_energy = 0.0;
  double total_energy() const { return kinetic_energy + internal_energy; }
};
Totals totals(const Particles& p, const double* state);

}  // namespace rubble::hydro
