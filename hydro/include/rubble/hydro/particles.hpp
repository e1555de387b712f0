// SPDX-License-Identifier: GPL-3.0-or-later
// SPH particles in structure-of-arrays form. The evolved variables live in
// one buffer, one block of N values per variable (x..., y..., z..., vx...,
// ..., h..., then the optional solid variables), so that an integrator
// (leapfrog, or SUNDIALS through an N_Vector) can wrap it without copies and
// the derivative routines can work on any buffer of the same layout.
//
// The optional variables exist only when a scene's effects need them
// (Layout): a fluid scene carries the nine base blocks and nothing else.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

namespace rubble::hydro {

/// The base evolved variables, in buffer order.
enum Var : int { X = 0, Y, Z, VX, VY, VZ, RHO, U, H, NVAR };

/// The optional evolved fields, in buffer order after the base variables.
/// Fields are the vocabulary the solid models share (P-alpha and
/// epsilon-alpha both evolve the distention): a model declares the fields it
/// evolves (its `evolves` set), and a run carries the union of its
/// materials' sets. A model with a field of its own adds it here and a row
/// to field_table.
enum class Field : int {
  stress,             ///< 5 blocks: deviatoric stress Sxx, Syy, Sxy, Sxz, Syz (Szz = -Sxx - Syy)
  damage,             ///< 1 block: delta = D^(1/3), the cube root of the tensile damage
  distention,         ///< 1 block: porosity distention alpha
  volumetric_strain,  ///< 1 block: eps_v = -ln(rho/rho_init) (epsilon-alpha)
  damage_tensor,      ///< 6 blocks: T (xx yy zz xy xz yz), the tensor damage D = T^3
  plastic_strain,     ///< 5 blocks (with the damage tensor): pseudo-plastic strain, as the stress
  reference_density,  ///< 1 block: the zero-pressure density of the filling-factor model
  count
};
inline constexpr int field_count = static_cast<int>(Field::count);

/// Which of the ARKODE absolute tolerances (ArkodeSettings) a field's blocks take.
enum class FieldTolerance { stress, damage, strain, distention, relative_only };

/// What the layout, the logs and the ARKODE tolerances need of a field.
struct FieldInfo {
  const char* name;               ///< as error messages name its blocks ("deviatoric stress")
  int blocks;                     ///< values per particle
  const char* const* components;  ///< a name per block (null for one block)
  FieldTolerance tolerance;
};
namespace field_detail {
inline constexpr const char* traceless[] = {"xx", "yy", "xy", "xz", "yz"};
inline constexpr const char* symmetric[] = {"xx", "yy", "zz", "xy", "xz", "yz"};
}  // namespace field_detail
inline constexpr FieldInfo field_table[field_count] = {
    {"deviatoric stress", 5, field_detail::traceless, FieldTolerance::stress},
    {"damage (cube root)", 1, nullptr, FieldTolerance::damage},
    {"distention", 1, nullptr, FieldTolerance::distention},
    {"volumetric strain", 1, nullptr, FieldTolerance::distention},
    {"damage tensor (cube root)", 6, field_detail::symmetric, FieldTolerance::damage},
    {"pseudo-plastic strain", 5, field_detail::traceless, FieldTolerance::strain},
    {"reference density", 1, nullptr, FieldTolerance::relative_only},
};

/// A set of fields.
class FieldSet {
 public:
  constexpr FieldSet() = default;
  constexpr FieldSet(std::initializer_list<Field> fields) {
    for (Field f : fields) bits_ |= bit(f);
  }
  constexpr bool has(Field f) const { return (bits_ & bit(f)) != 0; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr FieldSet& operator|=(FieldSet o) {
    bits_ |= o.bits_;
    return *this;
  }
  constexpr bool operator==(const FieldSet&) const = default;

 private:
  static constexpr unsigned bit(Field f) { return 1u << static_cast<int>(f); }
  unsigned bits_ = 0;
};

/// Which optional evolved variables a run carries: the index of the first
/// block of each field, or -1 when absent.
struct Layout {
  int nvar = NVAR;  ///< blocks in the state buffer
  std::array<int, field_count> first = filled(-1);
  int operator[](Field f) const { return first[static_cast<std::size_t>(f)]; }
  bool has(Field f) const { return (*this)[f] >= 0; }
  /// The layout of the fields in `fields`, in field_table order.
  static Layout with(FieldSet fields);
  bool operator==(const Layout&) const = default;

 private:
  static constexpr std::array<int, field_count> filled(int v) {
    std::array<int, field_count> a{};
    for (int& x : a) x = v;
    return a;
  }
};

/// Name of a variable block ("x", "density", "deviatoric stress xy", ...).
std::string var_name(const Layout& layout, int v);

struct Particles {
  std::size_t n = 0;
  Layout layout;
  std::vector<double> state;  ///< layout.nvar * n evolved values
  std::vector<double> mass;
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> material, body;
  // Weibull flaws (fracture only): particle i's activation strains, increasing,
  // are flaw_strain[flaw_start[i] .. flaw_start[i + 1]); active_flaws[i] counts
  // the ones activated so far (never decreases).
  std::vector<std::uint32_t> flaw_start;
  std::vector<double> flaw_strain;
  std::vector<std::int32_t> active_flaws;

  void resize(std::size_t count, const Layout& layout = {});
  double* var(int v) { return state.data() + static_cast<std::size_t>(v) * n; }
  const double* var(int v) const { return state.data() + static_cast<std::size_t>(v) * n; }
  bool has_flaws() const { return !flaw_start.empty(); }
  std::uint32_t flaw_count(std::size_t i) const { return flaw_start[i + 1] - flaw_start[i]; }
  /// Reorders every array so that new index k holds old particle order[k].
  void reorder(const std::vector<std::uint32_t>& order);
  /// Sorts the particles along the Morton curve (neighbours near in memory).
  void sort_along_curve();
  /// The Morton order of the current positions (apply it with reorder).
  std::vector<std::uint32_t> curve_order() const;
  /// Bytes held per particle (state, constants, flaws).
  double bytes_per_particle() const;
};

/// Conserved totals of a state (deterministic: summed in index order).
struct Totals {
  double mass = 0.0;
  double momentum[3] = {0, 0, 0};
  double angular_momentum[3] = {0, 0, 0};
  double kinetic_energy = 0.0;
  double internal_energy = 0.0;
  double potential_energy = 0.0;  ///< self-gravity (set by the run from Sph::potential_energy; 0 without)
  double total_energy() const { return kinetic_energy + internal_energy + potential_energy; }
};
Totals totals(const Particles& p, const double* state);

}  // namespace rubble::hydro
