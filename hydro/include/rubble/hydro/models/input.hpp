// SPDX-License-Identifier: GPL-3.0-or-later
// What a solid model's reader gets: its own table, the material's, the
// library's parameter sets, the EOS and the material's models read so far
// (solid.hpp reads strength, then fracture, then porosity).
#pragma once

#include <vector>

#include "rubble/core/config.hpp"
#include "rubble/hydro/eos.hpp"
#include "rubble/hydro/particles.hpp"
#include "rubble/core/params.hpp"

namespace rubble::hydro {

struct SolidModel;
struct SolidDefaults;
struct SolidParameter;

struct ModelInput {
  const config::Table& table;     ///< [materials.NAME.<kind>]
  const config::Table& material;  ///< [materials.NAME]
  const SolidDefaults& library;   ///< the library entry's parameter sets (empty for a material of the scene's own)
  const EquationOfState& eos;
  SolidModel& solid;  ///< the material's moduli and the models read before this one
};

/// The material's shear modulus from a strength table (`shear_modulus`,
/// required unless the library entry has one), into in.solid.
void read_shear_modulus(const ModelInput& in);
/// alpha0 of a [porosity] table: `porosity` phi (alpha0 = 1/(1 - phi)) or `alpha0`.
double read_distention(const config::Table& t);
/// The keys of those, for the registry.
KeyDoc shear_modulus_key();
KeyDoc bulk_modulus_key();
std::vector<KeyDoc> distention_keys();

}  // namespace rubble::hydro
