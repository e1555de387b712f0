// SPDX-License-Identifier: GPL-3.0-or-later
// The shipped material library: published parameter sets, each with its
// source. Scenes name a material from here and may override any parameter.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rubble/hydro/eos.hpp"
#include "rubble/hydro/solid.hpp"

namespace rubble::hydro {

struct MaterialEntry {
  std::string name;
  std::string description;
  std::string source;
  EquationOfState eos;
  /// Default solid parameters (the models themselves are off until a scene
  /// turns them on): moduli, yield, Weibull and P-alpha constants.
  SolidDefaults solid;
};

/// Every shipped material, in the order `rubble hydro materials` lists them.
const std::vector<MaterialEntry>& material_library();
/// The library entry of that name, or nullptr.
const MaterialEntry* find_material(std::string_view name);

struct EosParameter {
  std::string key;    ///< as in scenes: "rho0", "A", "E_iv", ...
  double value;       ///< SI
  std::string units;  ///< "kg/m^3", "Pa", "J/kg", "1"
  bool optional;      ///< a fully specified material may leave it out (its default is value)
};
/// The parameters of an EOS, for printing and for /Materials in state files.
std::vector<EosParameter> eos_parameters(const EquationOfState& eos);

/// Sets one parameter by its key; false if the EOS has no such parameter.
bool set_eos_parameter(EquationOfState& eos, const std::string& key, double value);

/// A default-constructed EOS of a model name ("tillotson", ...); false if unknown.
bool make_eos(const std::string& model, EquationOfState& out);
/// The EOS models' names, in the order of the EquationOfState variant.
std::vector<std::string> eos_models();

/// The reference (uncompressed) density of an EOS, 0 for an ideal gas.
double reference_density(const EquationOfState& eos);

}  // namespace rubble::hydro
