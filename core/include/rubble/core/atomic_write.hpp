// SPDX-License-Identifier: GPL-3.0-or-later
// Atomic file replacement: write under a temporary name in the same folder,
// then rename over the final name (rename(2) is atomic on POSIX file systems),
// so readers see the old file or the new one, never half of one.
#pragma once

#include <filesystem>
#include <string_view>

namespace rubble {

/// A unique temporary name next to `final_path` ("name.h5.tmp-<pid>-<n>").
std::filesystem::path temporary_sibling(const std::filesystem::path& final_path);

/// Renames `temp` to `final_path`, replacing it; throws RunError naming both.
void rename_over(const std::filesystem::path& temp, const std::filesystem::path& final_path);

/// Writes text atomically (XDMF sidecars, resolved configurations, tables).
void write_text_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace rubble
