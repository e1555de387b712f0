// SPDX-License-Identifier: GPL-3.0-or-later
// EOS "stiffened_gas": p = (gamma - 1) rho u - gamma p_inf (Harlow & Amsden 1971).
#pragma once

#include <span>

#include "rubble/hydro/eos/state.hpp"
#include "rubble/core/params.hpp"

namespace rubble::hydro {

struct StiffenedGas {
  static constexpr const char* name = "stiffened_gas";
  double gamma = 4.4;
  double p_inf = 6e8;  ///< Pa
  double sound_speed_min = 0.0;
  EosState evaluate(double rho, double u) const;
};

inline constexpr Param<StiffenedGas> stiffened_gas_params[] = {
    {"gamma", "1", &StiffenedGas::gamma, nullptr, Need::required},
    {"p_inf", "Pa", &StiffenedGas::p_inf, nullptr, Need::required},
    {"sound_speed_min", "m/s", &StiffenedGas::sound_speed_min},
};
/// The parameter list of the model (for the generic readers of eos.hpp).
inline std::span<const Param<StiffenedGas>> params_of(const StiffenedGas&) { return stiffened_gas_params; }

}  // namespace rubble::hydro
