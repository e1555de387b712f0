# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmark programs: they print figures; docs/performance.md records them.
function(rubble_bench name source library)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${library})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()
rubble_bench(rubble_hydro_bench hydro_bench.cpp rubble_hydro)
rubble_bench(rubble_hydro_accuracy hydro_accuracy.cpp rubble_hydro)
rubble_bench(rubble_gravity_bench gravity_bench.cpp rubble_core)
rubble_bench(rubble_nbody_bench nbody_bench.cpp rubble_nbody)
rubble_bench(rubble_nbody_accuracy nbody_accuracy.cpp rubble_nbody)
rubble_bench(rubble_handoff_bench handoff_bench.cpp rubble_handoff)
