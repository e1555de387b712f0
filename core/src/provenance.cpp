// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/core/provenance.hpp"

#include <omp.h>
#include <unistd.h>

#include <array>
#include <ctime>

#include "rubble/core/mpi.hpp"
#include "rubble/core/version.hpp"

namespace rubble {

std::string utc_now_iso() {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::array<char, 32> buf{};
  std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf.data();
}

namespace {
std::string& command_line() {
  static std::string text = "(library call)";
  return text;
}
}  // namespace

void set_command_line(int argc, char** argv) {
  std::string text;
  for (int k = 0; k < argc; ++k) {
    if (k) text += ' ';
    text += argv[k];
  }
  command_line() = text;
}

Provenance current_provenance() {
  Provenance p;
  p.command = command_line();
  p.version = version::version;
  p.git_revision = version::git_revision;
  p.compiler = version::compiler;
  p.compile_flags = version::compile_flags;
  p.build_type = version::build_type;
  p.threads = omp_get_max_threads();
  p.ranks = mpi::size();
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) == 0) p.host = host.data();
  static const std::string process_start = utc_now_iso();  // first call: the start of the run
  p.start_time = process_start;
  return p;
}

}  // namespace rubble
