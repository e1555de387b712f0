// SPDX-License-Identifier: GPL-3.0-or-later
// The subcommand registry of the `rubble` executable. Each stage offers one
// function that adds its subcommand to the CLI; commands.cpp lists them all.
#pragma once

#include <CLI/CLI.hpp>
#include <vector>

namespace rubble::app {

/// What the commands share: global flags and the exit code a command sets
/// when it finishes without an exception (e.g. `inspect --validate` on an
/// invalid file).
struct Context {
  bool verbose = false;
  int exit_code = 0;
};

struct Command {
  const char* name;
  void (*add)(CLI::App& parent, Context& ctx);
};

/// The built-in subcommands, in the order `rubble --help` lists them.
const std::vector<Command>& builtin_commands();

// Commands that live in apps/ because they span every format.
void add_inspect_command(CLI::App& parent, Context& ctx);
void add_formats_command(CLI::App& parent, Context& ctx);

}  // namespace rubble::app
