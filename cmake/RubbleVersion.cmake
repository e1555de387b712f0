# SPDX-License-Identifier: GPL-3.0-or-later
# Generates version.cpp at every build from `git describe` (falls back to the
# CMake project version outside a git checkout). The file is rewritten only
# when its text changes, so an unchanged revision triggers no rebuild.
set(RUBBLE_VERSION_CPP "${CMAKE_BINARY_DIR}/generated/rubble_version.cpp")
string(TOUPPER "${CMAKE_BUILD_TYPE}" _rubble_bt)
set(RUBBLE_COMPILE_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_rubble_bt}} -fno-math-errno")
if(RUBBLE_NATIVE)
  string(APPEND RUBBLE_COMPILE_FLAGS " -march=native")
endif()
if(RUBBLE_SANITIZE)
  string(APPEND RUBBLE_COMPILE_FLAGS " -fsanitize=address,undefined")
endif()
string(STRIP "${RUBBLE_COMPILE_FLAGS}" RUBBLE_COMPILE_FLAGS)
add_custom_target(rubble_version_stamp
  BYPRODUCTS "${RUBBLE_VERSION_CPP}"
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DOUTPUT=${RUBBLE_VERSION_CPP}
    -DPROJECT_VERSION=${PROJECT_VERSION}
    -DCOMPILER=${CMAKE_CXX_COMPILER_ID}\ ${CMAKE_CXX_COMPILER_VERSION}
    -DFLAGS=${RUBBLE_COMPILE_FLAGS}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -P ${CMAKE_SOURCE_DIR}/cmake/WriteVersion.cmake
  COMMENT "" VERBATIM)
