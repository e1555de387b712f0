// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/params.hpp"

#include <cstdio>

#include "rubble/core/units.hpp"

namespace rubble::hydro::params_detail {

double read_number(const config::Table& t, const char* key, const char* unit, const double* fallback) {
  const auto dim = units::parse_unit(unit).dimension;
  return fallback ? t.quantity_or(key, dim, *fallback) : t.quantity(key, dim);
}

bool read_flag(const config::Table& t, const char* key, bool fallback) { return t.get_or<bool>(key, fallback); }

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace rubble::hydro::params_detail
