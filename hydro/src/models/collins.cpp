// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/collins.hpp"

#include <algorithm>
#include <cmath>

namespace rubble::hydro {

Collins finish_collins(Collins c) {
  c.friction_intact = std::tan(c.friction_angle_intact);
  c.friction_damaged = std::tan(c.friction_angle_damaged);
  return c;
}

Collins read_collins(const config::Table& t, const Collins* library) {
  Collins m = read_params<Collins>(t, collins_params, library);
  if (m.cohesion < 0) t.fail("cohesion", "must not be negative");
  if (m.friction_angle_intact < 0 || m.friction_angle_intact >= 1.5707963)
    t.fail("friction_angle_intact", "expected an angle in [0, 90 deg)");
  if (m.friction_angle_damaged < 0 || m.friction_angle_damaged >= 1.5707963)
    t.fail("friction_angle_damaged", "expected an angle in [0, 90 deg)");
  if (!(m.yield_max > m.cohesion)) t.fail("yield_max", "must exceed the cohesion (Y_M > Y0)");
  return finish_collins(m);
}

double yield_stress(const Collins& m, double p, double D) {
  const double yi =
      p >= 0.0 ? m.cohesion + m.friction_intact * p / (1.0 + m.friction_intact * p / (m.yield_max - m.cohesion))
               : std::max(0.0, m.cohesion + m.friction_intact * p);
  const double yd = std::clamp(m.friction_damaged * p, 0.0, yi);
  return (1.0 - D) * yi + D * yd;
}

}  // namespace rubble::hydro
