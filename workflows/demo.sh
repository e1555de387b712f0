#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The main job: the end-to-end campaign on the embedded default scene
# (hydro -> handoff -> nbody -> orbits). Installs and builds what is missing
# first. Runs the stages that exist and says plainly which are not built yet.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${RUBBLE_BUILD_DIR:-$root/build}"
"$root/workflows/setup.sh"
rubble="$build/bin/rubble"
"$rubble" --version

# The subcommands this build has, from `rubble --help`.
available=$("$rubble" --help | awk '/^Subcommands:/ {on = 1; next} on && !NF {exit} on {print $1}')
stages=(hydro handoff nbody orbits)
missing=()
for s in "${stages[@]}"; do
  grep -qx "$s" <<<"$available" || missing+=("$s")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "demo: the end-to-end campaign needs the stages ${stages[*]}."
  echo "demo: not built yet: ${missing[*]}; so no campaign runs and no result is shown."
  echo "demo: what this build does: $(tr '\n' ' ' <<<"$available")(see 'rubble --help', docs/formats.md)."
  exit 0
fi
echo "demo: all stages are present, but the campaign workflow (workflows/Snakefile) is not written yet."
