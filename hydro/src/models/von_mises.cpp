// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/von_mises.hpp"

namespace rubble::hydro {

VonMises read_von_mises(const config::Table& t, const VonMises* library) {
  VonMises m = read_params<VonMises>(t, von_mises_params, library);
  if (m.cohesion < 0) t.fail("cohesion", "must not be negative");
  return m;
}

}  // namespace rubble::hydro
