// SPDX-License-Identifier: GPL-3.0-or-later
// rubble::hydro, the fragmentation-phase SPH stage: public entry points.
// The building blocks (kernels.hpp, eos.hpp, materials.hpp, neighbours.hpp)
// are public for tests, benchmarks and the stages that reuse them.
#pragma once

namespace CLI {
class App;
}

namespace rubble::hydro {

/// Adds `rubble hydro ...` (run, init, eos, materials) to the command line;
/// a run's exit code (130 after Ctrl-C) is stored in exit_code.
void add_hydro_command(CLI::App& parent, int& exit_code);

}  // namespace rubble::hydro
