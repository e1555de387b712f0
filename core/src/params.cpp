// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/core/params.hpp"

#include <charconv>

#include "rubble/core/units.hpp"

namespace rubble::params_detail {

double read_number(const config::Table& t, const char* key, const char* unit, const double* fallback) {
  const auto dim = units::parse_unit(unit).dimension;
  return fallback ? t.quantity_or(key, dim, *fallback) : t.quantity(key, dim);
}

bool read_flag(const config::Table& t, const char* key, bool fallback) { return t.get_or<bool>(key, fallback); }

std::string number_text(double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;  // the shortest text that reads back as v
  return std::string(buf, end);
}

}  // namespace rubble::params_detail
