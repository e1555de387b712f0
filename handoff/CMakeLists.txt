# SPDX-License-Identifier: GPL-3.0-or-later
# rubble_handoff: from SPH particles to fragments, statistics, beta and bodies.
add_library(rubble_handoff
  src/catalogue.cpp
  src/cluster.cpp
  src/read.cpp
  src/run.cpp)
target_include_directories(rubble_handoff PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rubble_handoff PUBLIC rubble_core PRIVATE CLI11::CLI11 Eigen3::Eigen HDF5::HDF5)
