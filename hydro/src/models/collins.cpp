// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/collins.hpp"

#include <algorithm>
#include <cmath>

#include "rubble/hydro/solid.hpp"

namespace rubble::hydro {

Collins finish_collins(Collins c) {
  c.friction_intact = std::tan(c.friction_angle_intact);
  c.friction_damaged = std::tan(c.friction_angle_damaged);
  return c;
}

std::vector<KeyDoc> Collins::keys() {
  std::vector<KeyDoc> v{shear_modulus_key()};
  for (auto& k : describe<Collins>(collins_params)) v.push_back(k);
  return v;
}

Collins Collins::read(const ModelInput& in) {
  read_shear_modulus(in);
  const config::Table& t = in.table;
  Collins m = read_params<Collins>(t, collins_params, in.library.collins ? &*in.library.collins : nullptr);
  if (m.cohesion < 0) t.fail("cohesion", "must not be negative");
  if (m.friction_angle_intact < 0 || m.friction_angle_intact >= 1.5707963)
    t.fail("friction_angle_intact", "expected an angle in [0, 90 deg)");
  if (m.friction_angle_damaged < 0 || m.friction_angle_damaged >= 1.5707963)
    t.fail("friction_angle_damaged", "expected an angle in [0, 90 deg)");
  if (!(m.yield_max > m.cohesion)) t.fail("yield_max", "must exceed the cohesion (Y_M > Y0)");
  return finish_collins(m);
}

void Collins::record(const SolidModel& s, std::vector<SolidParameter>& out) const {
  out.push_back({"shear_modulus", s.shear_modulus});
  out.push_back({"cohesion", cohesion});
  out.push_back({"friction_intact", friction_intact});
  out.push_back({"friction_damaged", friction_damaged});
  out.push_back({"yield_max", yield_max});
}

double Collins::yield(double p, double D, double, const SolidModel&) const { return yield_stress(*this, p, D); }

double yield_stress(const Collins& m, double p, double D) {
  const double yi =
      p >= 0.0 ? m.cohesion + m.friction_intact * p / (1.0 + m.friction_intact * p / (m.yield_max - m.cohesion))
               : std::max(0.0, m.cohesion + m.friction_intact * p);
  const double yd = std::clamp(m.friction_damaged * p, 0.0, yi);
  return (1.0 - D) * yi + D * yd;
}

}  // namespace rubble::hydro
