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
last=""
if has hydro; then
  echo "demo: stage 1/4, hydro: a 6 km/s impactor into a porous, cohesive basalt half-sphere (seed 001 set-up)"
  "$rubble" hydro run "$root/workflows/scenes/kinetic_impactor_porous.toml" --out "$run/hydro"
  last=$(ls "$run"/hydro/state_*.h5 | sort | tail -1)
  "$rubble" inspect --validate "$last"
  echo "demo: hydro outputs in $run/hydro (open series.xmf in ParaView; steps.csv has the energy log)"
else
  missing+=(hydro)
fi
if has handoff && [ -n "$last" ]; then
  echo "demo: stage 2/4, handoff: fragments, statistics, beta and N-body bodies of the last state"
  mkdir -p "$run/handoff"
  "$rubble" handoff "$last" --out "$run/handoff/fragments.h5" --bodies "$run/handoff/bodies.h5"
else
  has handoff || missing+=(handoff)
fi
if has nbody && [ -f "$run/handoff/bodies.h5" ]; then
  echo "demo: stage 3/4, nbody: the fragments under their own gravity for 2 hours, merging on contact"
  "$rubble" nbody run "$run/handoff/bodies.h5" --out "$run/nbody" --duration 2h --set run.outputs=4
else
  has nbody || missing+=(nbody)
fi
if has orbits && [ -f "$run/handoff/fragments.h5" ]; then
  echo "demo: stage 4/4, orbits: 20,000 fragments drawn from the handoff statistics, disrupted 15 days before"
  echo "      impact on seed 002's sample orbit (a = 0.968 au, e = 0.0242, i = 7.309 deg), patched conics"
  mkdir -p "$run/orbits"
  "$rubble" orbits disperse --fragments "$run/handoff/fragments.h5" --count 20000 \
    --a 0.968 --e 0.0242 --i 7.309 --epoch 2030-01-03 --lead-time 15d --model patched-conics \
    --out "$run/orbits/dispersion.h5" --summary "$run/orbits/summary.csv"
  echo "demo: the cost map over approach directions: rubble orbits sweep workflows/orbits/seed002_example.toml"
else
  has orbits || missing+=(orbits)
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "demo: not built yet: ${missing[*]}; the campaign stops there, and no result of those stages is shown."
fi
