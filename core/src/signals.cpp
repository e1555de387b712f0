// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/core/signals.hpp"

#include <atomic>
#include <csignal>

namespace rubble {
namespace {
std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) { g_signal = sig; }
}  // namespace

SignalGuard::SignalGuard() {
  g_signal = 0;
  old_int_ = std::signal(SIGINT, on_signal);
  old_term_ = std::signal(SIGTERM, on_signal);
}

SignalGuard::~SignalGuard() {
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
}

int SignalGuard::received() { return g_signal; }

}  // namespace rubble
