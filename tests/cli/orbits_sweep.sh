#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# orbits_sweep.sh RUBBLE MPIRUN CONFIG WORKDIR: a sweep gives the same table
# on 1 and 2 MPI ranks (and 1 or 2 threads), and a rerun after a lost task
# redoes only that task and gives the same table again.
set -euo pipefail
rubble=$1; mpirun=$2; config=$3; work=$4
rm -rf "$work"; mkdir -p "$work"
# Every column but the wall time must agree.
strip() { cut -d, -f1-19 "$1"; }
"$rubble" orbits sweep "$config" --out "$work/one" --threads 1 > "$work/one.log" 2>&1
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
  "$mpirun" --oversubscribe -np 2 "$rubble" orbits sweep "$config" --out "$work/two" --threads 2 > "$work/two.log" 2>&1
[ "$(wc -l < "$work/one/sweep.csv")" = 7 ] || { echo "expected 6 tasks in sweep.csv"; cat "$work/one/sweep.csv"; exit 1; }
if ! diff <(strip "$work/one/sweep.csv") <(strip "$work/two/sweep.csv"); then
  echo "orbits_sweep: 1 and 2 ranks differ"; exit 1
fi
# Lose one task and resume.
rm "$work/one/tasks/task_000003.csv"
"$rubble" orbits sweep "$config" --out "$work/one" > "$work/resume.log" 2>&1
grep -q "6 tasks (1 run on this rank, 5 already done)" "$work/resume.log" || { cat "$work/resume.log"; exit 1; }
diff <(strip "$work/one/sweep.csv") <(strip "$work/two/sweep.csv") || { echo "orbits_sweep: resumed table differs"; exit 1; }
# Another configuration in the same folder is refused.
if "$rubble" orbits sweep "$config" --out "$work/one" --set seed=8 > "$work/other.log" 2>&1; then
  echo "orbits_sweep: a changed configuration reused the old tasks"; exit 1
fi
grep -q "holds a sweep with another configuration" "$work/other.log" || { cat "$work/other.log"; exit 1; }
echo "orbits_sweep: 1 and 2 ranks agree; resume redid 1 task; a changed configuration is refused"
