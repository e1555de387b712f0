#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# rubble and SWIFT side by side on the same impact (docs/performance.md,
# "Side by side with SWIFT"): the same initial particles, 0 to 0.5 ms, fluid
# (SWIFT master, planetary hydro) and strength + fracture (SWIFT's
# planetary_mix_strength branch), rubble with one global step and with
# three time bins, 1 and 2 threads, ROUNDS interleaved rounds. Each run's
# figure is the wall time of its steps (rubble: steps.csv's wall_time;
# SWIFT: the sum of its per-step wall-clock column), start-up and I/O left
# out on both sides.
#
#   bench/swift/side_by_side.sh SWIFT_MASTER SWIFT_STRENGTH OUT [ROUNDS=3]
#
# SWIFT_MASTER: a SWIFT checkout built with
#   ./configure --with-hydro=planetary --with-equation-of-state=planetary \
#     --with-kernel=wendland-C2 --disable-mpi && make
# SWIFT_STRENGTH: its planetary_mix_strength branch built with
#   ./configure --with-hydro=remix --with-equation-of-state=planetary \
#     --with-kernel=wendland-C2 --enable-material-strength \
#     --with-strength-artificial-stress=basis-indp \
#     --with-strength-yield-stress=benz-asphaug \
#     --enable-strength-yield-stress-weakening-density \
#     --with-strength-damage=tensile-benz-asphaug --disable-mpi && make
# (the configure lines of its BasaltSphere example). Run from the
# repository root after building rubble (build/bin/rubble).
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,/^set -e/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
rubble=$(pwd)/build/bin/rubble
master=$(cd "$1" && pwd)
strength=$(cd "$2" && pwd)
mkdir -p "$3"
out=$(cd "$3" && pwd)
rounds=${4:-3}
for f in "$rubble" "$master/swift" "$strength/swift"; do
  [ -x "$f" ] || { echo "side_by_side.sh: $f is not an executable (build it first)" >&2; exit 2; }
done
cd "$out"
# the initial particles, from rubble's scenes, as SWIFT initial conditions
"$rubble" hydro run "$here/impact_fluid.toml" --until "1 us" --out ic_fluid > ic_fluid.log 2>&1
"$rubble" hydro run "$here/impact_solid.toml" --until "1 us" --out ic_solid > ic_solid.log 2>&1
/usr/bin/python3 "$here/to_swift.py" ic_fluid/state_0000.h5 swift_fluid_ic.hdf5 103
/usr/bin/python3 "$here/to_swift.py" ic_solid/state_0000.h5 swift_solid_ic.hdf5 1000 --flaws "$strength"
cp "$here/swift_fluid.yml" "$here/swift_solid.yml" .
cp "$strength/examples/Planetary/BasaltSphere/Til_basalt_eos_params.txt" \
   "$strength/examples/Planetary/BasaltSphere/Til_basalt_mat_params.yml" .

swift_run() {  # swift_run BIN YML THREADS NAME
  local dir="run_$4_$3"
  rm -rf "$dir" && mkdir "$dir"
  (cd "$dir" && ln -s ../*.hdf5 ../swift_*.yml ../Til_* . && "$1" --hydro --limiter --threads="$3" "$2" > log.txt 2>&1)
  grep -E '^ +[0-9]+ ' "$dir/log.txt" | awk -v n="$4" -v t="$3" \
    '{s += $13; u += $8} END {printf "%s %d %.3f %d %d\n", n, t, s / 1000, NR - 1, u}'
}
rubble_run() {  # rubble_run SCENE BINS THREADS NAME
  local dir="run_$4_$3"
  rm -rf "$dir"
  "$rubble" hydro run "$here/$1" --threads "$3" --set numerics.time_bins="$2" --out "$dir" > "$dir.log" 2>&1
  tail -1 "$dir/steps.csv" | awk -F, -v n="$4" -v t="$3" '{printf "%s %d %.3f %d -\n", n, t, $NF, $1}'
}
: > results.txt
for r in $(seq "$rounds"); do
  for t in 1 2; do
    rubble_run impact_fluid.toml 0 "$t" rubble_fluid_global >> results.txt
    rubble_run impact_fluid.toml 3 "$t" rubble_fluid_3bins >> results.txt
    swift_run "$master/swift" swift_fluid.yml "$t" swift_fluid >> results.txt
    rubble_run impact_solid.toml 0 "$t" rubble_solid_global >> results.txt
    rubble_run impact_solid.toml 3 "$t" rubble_solid_3bins >> results.txt
    swift_run "$strength/swift" swift_solid.yml "$t" swift_strength >> results.txt
  done
  echo "round $r done" >&2
done
# wall seconds per simulated ms (the runs cover 0.5 ms): medians and ranges
/usr/bin/python3 - results.txt <<'PY'
import collections, statistics, sys
runs = collections.defaultdict(list)
steps = {}
for line in open(sys.argv[1]):
    name, threads, wall, nsteps, updates = line.split()
    runs[(name, int(threads))].append(float(wall) / 0.5)
    steps[name] = nsteps
print("%-20s %7s %9s %17s %6s" % ("run", "threads", "median", "range", "steps"))
for (name, t), v in sorted(runs.items()):
    print("%-20s %7d %9.2f %8.2f-%-8.2f %6s" % (name, t, statistics.median(v), min(v), max(v), steps[name]))
PY
