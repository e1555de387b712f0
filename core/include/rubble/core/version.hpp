// SPDX-License-Identifier: GPL-3.0-or-later
// Build identity, generated at build time by cmake/WriteVersion.cmake.
#pragma once

namespace rubble::version {
extern const char* const version;        ///< `git describe`, or the CMake project version
extern const char* const git_revision;   ///< full commit hash, "-dirty" if the tree had changes
extern const char* const compiler;       ///< compiler id and version
extern const char* const compile_flags;  ///< C++ flags of the build type in use
extern const char* const build_type;     ///< CMake build type
}  // namespace rubble::version
