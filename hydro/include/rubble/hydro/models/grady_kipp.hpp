// SPDX-License-Identifier: GPL-3.0-or-later
// Fracture model "grady_kipp": scalar damage from Weibull flaws (Grady &
// Kipp 1980; Benz & Asphaug 1995; Rutz n.d. eqs 9-13). A particle's flaws
// open when the local strain eps = sigma_1 / ((1 - D) E) of its damaged
// stress passes their activation strains; once one is open,
// d D^(1/3)/dt = c_g / R_s (flaws.hpp), capped at (n_active / n_flaws)^(1/3).
// The damaged stress is sigma = -p^ I + (1 - D) S with p^ = p in compression
// and (1 - D) p in tension (eqs 9-10). Evolved: D^(1/3) ("Damage").
#pragma once

#include <cmath>

#include <vector>

#include "rubble/hydro/models/flaws.hpp"

namespace rubble::hydro {

struct GradyKipp {
  static constexpr const char* name = "grady_kipp";
  static constexpr const char* fields = "Damage ActiveFlaws TotalFlaws";
  static constexpr FieldSet evolves{Field::damage};  ///< the state fields it evolves
  static constexpr const char* effect = "fracture (Grady-Kipp Weibull flaws, scalar damage)";  ///< for the run log
  Weibull flaws;
  static std::vector<KeyDoc> keys() { return fracture_keys(); }
  static GradyKipp read(const ModelInput& in) { return {read_fracture(in)}; }
  void record(const SolidModel& s, std::vector<SolidParameter>& out) const { record_fracture(flaws, s, out); }
};

/// The local strain that opens flaws: sigma_1 / ((1 - D) E), 0 once D = 1.
inline double scalar_strain(double max_principal_stress, double damage, double youngs_modulus) {
  return damage < 1.0 ? max_principal_stress / ((1.0 - damage) * youngs_modulus) : 0.0;
}

/// Whether particle i's D^(1/3), d, grows: it has `active` flaws open (the
/// most ever) of its flaw count and d is below the cap (active / n_flaws)^(1/3).
/// It then grows at the crack rate (flaws.hpp), and not at all otherwise.
inline bool scalar_damage_grows(double d, std::uint32_t active, std::uint32_t n_flaws) {
  const double cap = n_flaws ? std::cbrt(static_cast<double>(active) / n_flaws) : 1.0;
  return active > 0 && d < cap;
}

}  // namespace rubble::hydro
