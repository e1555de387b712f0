// SPDX-License-Identifier: GPL-3.0-or-later
// Small helpers the benchmark programs share.
#pragma once

#include <sys/resource.h>

#include <sstream>
#include <string>
#include <vector>

namespace rubble::bench {

/// "1e4,1e5" -> {1e4, 1e5}.
inline std::vector<double> number_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
  return v;
}

/// Peak resident memory of this process so far [bytes].
inline double peak_rss_bytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) * 1024.0;
}

}  // namespace rubble::bench
