# SPDX-License-Identifier: GPL-3.0-or-later
# Writes OUT (a C++ source) holding the population CSV tables of DATA_DIR as
# string literals, so the executable needs no data files at run time.
set(body "// Generated from orbits/data by orbits/embed.cmake; do not edit.\n#include \"population_data.hpp\"\n\nnamespace rubble::orbits::data {\nnamespace {\n")
foreach(pop neo pha)
  foreach(kind marginal joint)
    file(READ "${DATA_DIR}/${pop}_${kind}.csv" text)
    string(APPEND body "constexpr const char ${pop}_${kind}[] = R\"rubble_csv(${text})rubble_csv\";\n")
  endforeach()
endforeach()
string(APPEND body "}  // namespace\n\nstd::optional<Tables> population_tables(const std::string& name) {\n")
foreach(pop neo pha)
  string(APPEND body "  if (name == \"${pop}\") return Tables{${pop}_marginal, ${pop}_joint};\n")
endforeach()
string(APPEND body "  return std::nullopt;\n}\n\n}  // namespace rubble::orbits::data\n")
file(WRITE "${OUT}.tmp" "${body}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
