# SPDX-License-Identifier: GPL-3.0-or-later
# rubble_orbits: impacting orbits, debris dispersion, impacting mass, asymptote optimisation.
set(_pop_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(_pop_cpp ${CMAKE_CURRENT_BINARY_DIR}/population_data.cpp)
set(_pop_csv ${_pop_data}/neo_marginal.csv ${_pop_data}/neo_joint.csv ${_pop_data}/pha_marginal.csv ${_pop_data}/pha_joint.csv)
add_custom_command(
  OUTPUT ${_pop_cpp}
  COMMAND ${CMAKE_COMMAND} -DDATA_DIR=${_pop_data} -DOUT=${_pop_cpp} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${_pop_csv} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding the NEO population tables")

add_library(rubble_orbits
  src/cloud.cpp
  src/ephemeris.cpp
  src/kepler.cpp
  src/optimise.cpp
  src/population.cpp
  src/propagate.cpp
  src/propagate_lvlh.cpp
  src/propagate_numerical.cpp
  src/propagate_two_body.cpp
  src/solver.cpp
  src/sweep.cpp
  ${_pop_cpp})
target_include_directories(rubble_orbits PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rubble_orbits PUBLIC rubble_core Eigen3::Eigen PRIVATE rubble_handoff OpenMP::OpenMP_CXX rubble::erfa GSL::gsl Boost::headers)
# Boost.Odeint's steppers hold std::array members that GCC 12 reports as
# "may be used uninitialized" when instantiated (a false positive inside Boost).
set_source_files_properties(src/propagate.cpp src/propagate_lvlh.cpp src/propagate_numerical.cpp src/propagate_two_body.cpp
                            PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# `rubble orbits` (solve, sample, disperse, sweep): the command line, linked
# only into the rubble executable.
add_library(rubble_orbits_cli cli/cli.cpp)
target_include_directories(rubble_orbits_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli/include)
target_link_libraries(rubble_orbits_cli PRIVATE rubble_orbits CLI11::CLI11 OpenMP::OpenMP_CXX)
