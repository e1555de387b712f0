#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The main job: the end-to-end campaign on the embedded default scene
# (hydro -> handoff -> nbody -> orbits). Installs and builds what is missing
# first. Runs the stages that exist and says plainly which are not built yet.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${RUBBLE_BUILD_DIR:-$root/build}"
run="${RUBBLE_DEMO_DIR:-$root/runs/demo}"
"$root/workflows/setup.sh"
rubble="$build/bin/rubble"
"$rubble" --version

# The subcommands this build has, from `rubble --help`.
available=$("$rubble" --help | awk '/^Subcommands:/ {on = 1; next} on && !NF {exit} on {print $1}')
has() { grep -qx "$1" <<<"$available"; }

missing=()
if has hydro; then
  echo "demo: stage 1/4, hydro: aluminium sphere into a basalt half-sphere at 5 km/s (fluid only)"
  "$rubble" hydro run "$root/workflows/scenes/impact_fluid.toml" --out "$run/hydro"
  last=$(ls "$run"/hydro/state_*.h5 | sort | tail -1)
  "$rubble" inspect --validate "$last"
  echo "demo: hydro outputs in $run/hydro (open series.xmf in ParaView; steps.csv has the energy log)"
else
  missing+=(hydro)
fi
for s in handoff nbody orbits; do has "$s" || missing+=("$s"); done
if has nbody && ! has handoff; then
  # Without the handoff the hydro fragments cannot become N-body bodies yet;
  # the N-body stage runs on its own, on a generated cloud, and says so.
  echo "demo: stage 3/4, nbody, on its own (the handoff that would feed it the hydro fragments is not built):"
  echo "demo: a cold cloud of 1000 spheres collapsing and merging"
  "$rubble" nbody run "$root/workflows/nbody/cloud_collapse.toml" --out "$run/nbody"
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "demo: not built yet: ${missing[*]}; the campaign stops here, and no fragment, reaccumulation or"
  echo "demo: impacting-mass result is shown."
fi
