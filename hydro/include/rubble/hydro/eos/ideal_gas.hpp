// SPDX-License-Identifier: GPL-3.0-or-later
// EOS "ideal_gas": p = (gamma - 1) rho u.
#pragma once

#include <span>

#include "rubble/hydro/eos/state.hpp"
#include "rubble/core/params.hpp"

namespace rubble::hydro {

struct IdealGas {
  static constexpr const char* name = "ideal_gas";
  double gamma = 1.4;
  double sound_speed_min = 0.0;  ///< floor [m/s]
  EosState evaluate(double rho, double u) const;
};

inline constexpr Param<IdealGas> ideal_gas_params[] = {
    {"gamma", "1", &IdealGas::gamma, nullptr, Need::required},
    {"sound_speed_min", "m/s", &IdealGas::sound_speed_min},
};
/// The parameter list of the model (for the generic readers of eos.hpp).
inline std::span<const Param<IdealGas>> params_of(const IdealGas&) { return ideal_gas_params; }

}  // namespace rubble::hydro
