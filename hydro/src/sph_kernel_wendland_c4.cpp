// SPDX-License-Identifier: GPL-3.0-or-later
// The pair loops of the WendlandC4 kernel (one translation unit per kernel).
#include "sph_force.hpp"

namespace rubble::hydro {
template TimestepLimit Sph::dispatch<WendlandC4>(const Particles&, const double*, double*);
}  // namespace rubble::hydro
