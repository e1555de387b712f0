// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/core/log.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <mutex>

#include "rubble/core/error.hpp"
#include "rubble/core/provenance.hpp"

namespace rubble::log {
namespace {
std::atomic<int> g_level{static_cast<int>(Level::info)};
int g_rank = 0;
int g_size = 1;
std::mutex g_mutex;
}  // namespace

void set_level(Level l) { g_level = static_cast<int>(l); }
Level level() { return static_cast<Level>(g_level.load()); }

Level parse_level(std::string_view name) {
  if (name == "error") return Level::error;
  if (name == "warn" || name == "warning") return Level::warn;
  if (name == "info") return Level::info;
  if (name == "debug") return Level::debug;
  throw InputError("unknown log level '" + std::string(name) + "' (use error, warn, info or debug)");
}

void set_rank(int rank, int size) {
  g_rank = rank;
  g_size = size;
}

void write(Level l, const std::string& line) {
  if (static_cast<int>(l) > g_level.load()) return;
  if (g_rank != 0 && l >= Level::info) return;
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  std::array<char, 16> ts{};
  std::strftime(ts.data(), ts.size(), "%H:%M:%S", &tm);
  const char* tag = l == Level::error ? " error:" : l == Level::warn ? " warning:" : l == Level::debug ? " debug:" : "";
  std::string rank = g_size > 1 ? " r" + std::to_string(g_rank) : "";
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "[rubble %s%s]%s %s\n", ts.data(), rank.c_str(), tag, line.c_str());
  std::fflush(stderr);
}

void banner(const Provenance& p) {
  info("rubble ", p.version, " (", p.git_revision, "), ", p.build_type, " build, ", p.compiler);
  info("command: ", p.command);
  info("threads: ", p.threads, ", MPI ranks: ", p.ranks, ", host: ", p.host, ", started ", p.start_time);
}

}  // namespace rubble::log
