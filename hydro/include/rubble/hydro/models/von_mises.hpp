// SPDX-License-Identifier: GPL-3.0-or-later
// Strength model "von_mises": a constant yield stress, Y = Y0 (the yield
// limiter of Rutz n.d. eq. 16 with a pressure-independent Y). The elastic
// part, Hooke's law in Jaumann form, is common to every strength model
// (solid.hpp); this model only sets Y.
#pragma once

#include <span>

#include "rubble/hydro/models/params.hpp"

namespace rubble::hydro {

struct VonMises {
  static constexpr const char* name = "von_mises";
  double cohesion = 0.0;  ///< Y [Pa]
};

inline constexpr Param<VonMises> von_mises_params[] = {
    {"cohesion", "Pa", &VonMises::cohesion, nullptr, Need::required},
};

/// [materials.NAME.strength] model = "von_mises" (the shear modulus is the material's: solid.hpp).
VonMises read_von_mises(const config::Table& t, const VonMises* library);

inline double yield_stress(const VonMises& m, double /*pressure*/, double /*damage*/) { return m.cohesion; }

}  // namespace rubble::hydro
