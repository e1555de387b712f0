# SPDX-License-Identifier: GPL-3.0-or-later
# rubble_core: what two or more stages share (units, configuration, HDF5 and the
# file formats, XDMF, logging and progress, random streams, MPI). Nothing here
# knows about any one stage.
add_library(rubble_core
  src/atomic_write.cpp
  src/config.cpp
  src/ellipsoid.cpp
  src/formats.cpp
  src/h5.cpp
  src/log.cpp
  src/mpi.cpp
  src/octree.cpp
  src/params.cpp
  src/progress.cpp
  src/provenance.cpp
  src/random.cpp
  src/sfc.cpp
  src/signals.cpp
  src/units.cpp
  src/xdmf.cpp
  ${RUBBLE_VERSION_CPP})
add_dependencies(rubble_core rubble_version_stamp)
target_include_directories(rubble_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rubble_core
  PUBLIC rubble_options tomlplusplus::tomlplusplus Eigen3::Eigen
  PRIVATE HDF5::HDF5 MPI::MPI_CXX Boost::headers)
# The tree's interaction sums fuse their multiply-adds (the x86-64-v3 and -v4
# clones have FMA; ISO C++ mode turns contraction off by default).
set_source_files_properties(src/octree.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast;-fno-trapping-math")
