# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmark programs: they print figures; docs/performance.md records them.
add_executable(rubble_hydro_bench hydro_bench.cpp)
target_link_libraries(rubble_hydro_bench PRIVATE rubble_hydro)
set_target_properties(rubble_hydro_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_executable(rubble_hydro_accuracy hydro_accuracy.cpp)
target_link_libraries(rubble_hydro_accuracy PRIVATE rubble_hydro)
set_target_properties(rubble_hydro_accuracy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_executable(rubble_gravity_bench gravity_bench.cpp)
target_link_libraries(rubble_gravity_bench PRIVATE rubble_core)
set_target_properties(rubble_gravity_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_executable(rubble_nbody_bench nbody_bench.cpp)
target_link_libraries(rubble_nbody_bench PRIVATE rubble_nbody)
set_target_properties(rubble_nbody_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
