// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/von_mises.hpp"

#include "rubble/hydro/solid.hpp"

namespace rubble::hydro {

std::vector<KeyDoc> VonMises::keys() {
  std::vector<KeyDoc> v{shear_modulus_key()};
  for (auto& k : describe<VonMises>(von_mises_params)) v.push_back(k);
  return v;
}

VonMises VonMises::read(const ModelInput& in) {
  read_shear_modulus(in);
  const VonMises* lib = in.library.von_mises ? &*in.library.von_mises : nullptr;
  VonMises m = read_params<VonMises>(in.table, von_mises_params, lib);
  if (m.cohesion < 0) in.table.fail("cohesion", "must not be negative");
  return m;
}

void VonMises::record(const SolidModel& s, std::vector<SolidParameter>& out) const {
  out.push_back({"shear_modulus", s.shear_modulus});
  out.push_back({"cohesion", cohesion});
}

double VonMises::yield(double p, double D, double, const SolidModel&) const { return yield_stress(*this, p, D); }

}  // namespace rubble::hydro
