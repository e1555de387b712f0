# SPDX-License-Identifier: GPL-3.0-or-later
# rubble_hydro: the SPH fragmentation stage.
add_library(rubble_hydro
  src/arkode.cpp
  src/eos.cpp
  src/eos/ideal_gas.cpp
  src/eos/murnaghan.cpp
  src/eos/stiffened_gas.cpp
  src/eos/tillotson.cpp
  src/kernels.cpp
  src/lattice.cpp
  src/leapfrog.cpp
  src/materials.cpp
  src/models/collins.cpp
  src/models/epsilon_alpha.cpp
  src/models/filling_factor.cpp
  src/models/flaws.cpp
  src/models/grady_kipp.cpp
  src/models/p_alpha.cpp
  src/models/tensor_damage.cpp
  src/models/von_mises.cpp
  src/neighbours.cpp
  src/particles.cpp
  src/scene.cpp
  src/scene_bodies.cpp
  src/scene_materials.cpp
  src/scene_particles.cpp
  src/scene_shapes.cpp
  src/scene_sources.cpp
  src/simulation.cpp
  src/solid.cpp
  src/sources.cpp
  src/sph.cpp
  src/sph_kernel_cubic_spline.cpp
  src/sph_kernel_wendland_c2.cpp
  src/sph_kernel_wendland_c4.cpp
  src/sph_kernel_wendland_c6.cpp)
target_include_directories(rubble_hydro PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rubble_hydro PUBLIC rubble_core PRIVATE Eigen3::Eigen SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared)

# `rubble hydro` (run, init, eos, materials): the command line, linked only
# into the rubble executable.
add_library(rubble_hydro_cli cli/cli.cpp)
target_include_directories(rubble_hydro_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli/include)
target_link_libraries(rubble_hydro_cli PRIVATE rubble_hydro CLI11::CLI11)

# Verification problems and their exact solutions (Sod, Sedov, Noh, the
# elastic wave, ...): linked only by the tests and the benchmarks.
add_library(rubble_hydro_problems verification/problems.cpp)
target_include_directories(rubble_hydro_problems PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/verification/include)
target_link_libraries(rubble_hydro_problems PUBLIC rubble_hydro)
