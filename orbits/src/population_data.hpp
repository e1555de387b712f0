// SPDX-License-Identifier: GPL-3.0-or-later
// The population tables of orbits/data, compiled in (generated at build time
// by orbits/CMakeLists.txt from the CSV files).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace rubble::orbits::data {

struct Tables {
  std::string_view marginal, joint;
};
std::optional<Tables> population_tables(const std::string& name);

}  // namespace rubble::orbits::data
