# SPDX-License-Identifier: GPL-3.0-or-later
# Finds every dependency of rubble. Each one names the Debian package that
# provides it, so a missing one says what to install (or run workflows/setup.sh).

macro(rubble_require name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR
      "rubble needs ${name}, which was not found. Install the Debian package "
      "'${debian_package}' (apt-get install ${debian_package}) or run ./workflows/setup.sh.")
  endif()
endmacro()

rubble_require(OpenMP      "g++ (libgomp1)" COMPONENTS CXX)
rubble_require(Eigen3      libeigen3-dev 3.3 CONFIG)
rubble_require(HDF5        libhdf5-dev COMPONENTS C)
rubble_require(MPI         "libopenmpi-dev openmpi-bin" COMPONENTS C CXX)
rubble_require(SUNDIALS    libsundials-dev 6 CONFIG)
rubble_require(GSL         libgsl-dev)
rubble_require(Boost       libboost-dev 1.74 CONFIG)
rubble_require(tomlplusplus libtomlplusplus-dev 3 CONFIG)
rubble_require(CLI11       libcli11-dev 2 CONFIG)

# ERFA (the IAU SOFA routines under a BSD licence) ships no CMake package.
find_path(ERFA_INCLUDE_DIR erfa.h)
find_library(ERFA_LIBRARY erfa)
if(NOT ERFA_INCLUDE_DIR OR NOT ERFA_LIBRARY)
  message(FATAL_ERROR "rubble needs ERFA, which was not found. Install the Debian package 'liberfa-dev' "
                      "(apt-get install liberfa-dev) or run ./workflows/setup.sh.")
endif()
add_library(rubble::erfa INTERFACE IMPORTED)
target_include_directories(rubble::erfa INTERFACE ${ERFA_INCLUDE_DIR})
target_link_libraries(rubble::erfa INTERFACE ${ERFA_LIBRARY})

if(HDF5_IS_PARALLEL)
  message(STATUS "rubble: HDF5 is the parallel (MPI) build")
endif()

if(RUBBLE_TESTS)
  rubble_require(GTest     "libgtest-dev libgmock-dev")
  find_program(RUBBLE_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT RUBBLE_SYSTEM_PYTHON)
    message(FATAL_ERROR "rubble's tests need /usr/bin/python3 with python3-numpy, python3-h5py and python3-yt "
                        "(apt-get install python3-numpy python3-h5py python3-yt) or run ./workflows/setup.sh.")
  endif()
endif()
if(RUBBLE_BENCH)
  rubble_require(benchmark libbenchmark-dev)
endif()
