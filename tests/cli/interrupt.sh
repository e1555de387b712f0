#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Ctrl-C test: start a long hydro run, send SIGINT once it is stepping, and
# check that it exits with 130 after writing a valid state file.
# Usage: interrupt.sh RUBBLE SCENE DIR
set -u
rubble=$1; scene=$2; dir=$3
rm -rf "$dir"; mkdir -p "$dir"
"$rubble" hydro run "$scene" --out "$dir" --set run.end_time=10 > "$dir/log.txt" 2>&1 &
pid=$!
for _ in $(seq 1 200); do [ -f "$dir/steps.csv" ] && [ "$(wc -l < "$dir/steps.csv")" -gt 3 ] && break; sleep 0.1; done
kill -INT "$pid"
wait "$pid"; rc=$?
cat "$dir/log.txt"
[ "$rc" = 130 ] || { echo "interrupt.sh: exit code $rc, expected 130"; exit 1; }
last=$(ls "$dir"/state_*.h5 | sort | tail -1)
[ "$last" != "$dir/state_0000.h5" ] || { echo "interrupt.sh: no state written at the interruption"; exit 1; }
"$rubble" inspect --validate "$last" || exit 1
grep -q "interrupted by Ctrl-C" "$dir/log.txt" || { echo "interrupt.sh: the log does not say so"; exit 1; }
echo "interrupt.sh: interrupted run wrote $last"
