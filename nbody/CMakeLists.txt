# SPDX-License-Identifier: GPL-3.0-or-later
# rubble_nbody: the N-body reaccumulation stage.
add_library(rubble_nbody
  src/bodies.cpp
  src/collisions.cpp
  src/collisions/bounce.cpp
  src/collisions/merge.cpp
  src/collisions/soft_sphere.cpp
  src/initial.cpp
  src/run.cpp
  src/system.cpp)
target_include_directories(rubble_nbody PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rubble_nbody PUBLIC rubble_core PRIVATE Eigen3::Eigen)

# `rubble nbody` (run): the command line, linked only into the rubble executable.
add_library(rubble_nbody_cli cli/cli.cpp)
target_include_directories(rubble_nbody_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli/include)
target_link_libraries(rubble_nbody_cli PRIVATE rubble_nbody CLI11::CLI11)
