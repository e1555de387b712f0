// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/core/atomic_write.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "rubble/core/error.hpp"

namespace rubble {

std::filesystem::path temporary_sibling(const std::filesystem::path& final_path) {
  static std::atomic<unsigned> counter{0};
  auto name = final_path.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
              std::to_string(counter.fetch_add(1));
  return final_path.parent_path() / name;
}

void rename_over(const std::filesystem::path& temp, const std::filesystem::path& final_path) {
  std::error_code ec;
  std::filesystem::rename(temp, final_path, ec);
  if (ec) {
    std::filesystem::remove(temp);
    throw RunError("cannot rename " + temp.string() + " to " + final_path.string() + ": " + ec.message());
  }
}

void write_text_atomically(const std::filesystem::path& path, std::string_view text) {
  auto temp = temporary_sibling(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw RunError("cannot write " + temp.string() + ": " + std::strerror(errno));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(temp);
      throw RunError("writing " + temp.string() + " failed (disk full?)");
    }
  }
  rename_over(temp, path);
}

}  // namespace rubble
