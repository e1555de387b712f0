#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The hydro benchmark matrix of docs/performance.md: N = 1e4, 1e5, 1e6 at
# about 50 and 100 neighbours, 1 and 2 threads, leapfrog and ARKODE
# (Dormand-Prince). Prints one line per run.
set -euo pipefail
bin="${1:-build/bin}/rubble_hydro_bench"
for n in 10000 100000 1000000; do
  steps=10; [ "$n" = 1000000 ] && steps=2
  for k in 50 100; do
    for t in 1 2; do
      "$bin" --n "$n" --neighbours "$k" --threads "$t" --steps "$steps"
      "$bin" --n "$n" --neighbours "$k" --threads "$t" --steps $(( steps > 2 ? steps / 2 : 1 )) --integrator arkode
    done
  done
done
