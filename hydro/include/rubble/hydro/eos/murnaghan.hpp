// SPDX-License-Identifier: GPL-3.0-or-later
// EOS "murnaghan": p = K0/n [(rho/rho0)^n - 1] (Murnaghan 1944), no
// dependence on u.
#pragma once

#include <span>

#include "rubble/hydro/eos/state.hpp"
#include "rubble/core/params.hpp"

namespace rubble::hydro {

struct Murnaghan {
  static constexpr const char* name = "murnaghan";
  double rho0 = 0.0;  ///< kg/m^3
  double K0 = 0.0;    ///< bulk modulus at rho0 [Pa]
  double n = 4.0;     ///< dK/dp
  double sound_speed_min = 0.0;
  EosState evaluate(double rho, double u) const;
};

inline constexpr Param<Murnaghan> murnaghan_params[] = {
    {"rho0", "kg/m^3", &Murnaghan::rho0, nullptr, Need::required},
    {"K0", "Pa", &Murnaghan::K0, nullptr, Need::required},
    {"n", "1", &Murnaghan::n, nullptr, Need::required},
    {"sound_speed_min", "m/s", &Murnaghan::sound_speed_min},
};
/// The parameter list of the model (for the generic readers of eos.hpp).
inline std::span<const Param<Murnaghan>> params_of(const Murnaghan&) { return murnaghan_params; }

}  // namespace rubble::hydro
