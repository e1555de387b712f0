# SPDX-License-Identifier: GPL-3.0-or-later
# rubble_handoff: from SPH particles to fragments, statistics, beta and bodies.
add_library(rubble_handoff
  src/catalogue.cpp
  src/cluster.cpp
  src/outcome.cpp
  src/read.cpp
  src/run.cpp)
target_include_directories(rubble_handoff PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rubble_handoff PUBLIC rubble_core PRIVATE Eigen3::Eigen HDF5::HDF5)

# `rubble handoff`: the command line, linked only into the rubble executable.
add_library(rubble_handoff_cli cli/cli.cpp)
target_include_directories(rubble_handoff_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli/include)
target_link_libraries(rubble_handoff_cli PRIVATE rubble_handoff CLI11::CLI11)
