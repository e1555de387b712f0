// SPDX-License-Identifier: GPL-3.0-or-later
// Strength model "von_mises": a constant yield stress, Y = Y0 (the yield
// limiter of Rutz n.d. eq. 16 with a pressure-independent Y). The elastic
// part, Hooke's law in Jaumann form, is common to every strength model
// (solid.hpp); this model only sets Y.
#pragma once

#include <span>
#include <vector>

#include "rubble/hydro/models/input.hpp"
#include "rubble/core/params.hpp"

namespace rubble::hydro {

struct VonMises {
  static constexpr const char* name = "von_mises";
  static constexpr const char* fields = "DeviatoricStress";
  static constexpr FieldSet evolves{Field::stress};                                   ///< the state fields it evolves
  static constexpr const char* effect = "strength (Hooke/Jaumann, von Mises yield)";  ///< for the run log
  double cohesion = 0.0;                                                              ///< Y [Pa]
  static std::vector<KeyDoc> keys();  ///< its scene keys, with the material's moduli it reads
  static VonMises read(const ModelInput& in);
  void record(const SolidModel& s, std::vector<SolidParameter>& out) const;  ///< for /Materials
  double yield(double p, double D, double rho, const SolidModel& s) const;
};

inline constexpr Param<VonMises> von_mises_params[] = {
    {"cohesion", "Pa", &VonMises::cohesion, nullptr, Need::required},
};

inline double yield_stress(const VonMises& m, double /*pressure*/, double /*damage*/) { return m.cohesion; }

}  // namespace rubble::hydro
