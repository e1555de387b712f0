#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs what is missing, builds, and runs the test suite with CTest.
#   ./workflows/test.sh                 the default suite (everything but `validation`)
#   ./workflows/test.sh --validation    the long validation runs only
#   ./workflows/test.sh -- ARGS...      extra arguments for ctest (e.g. -R Config)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${RUBBLE_BUILD_DIR:-$root/build}"
select=(-LE validation)
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --validation) select=(-L validation); shift ;;
    --) shift; extra=("$@"); break ;;
    *) echo "usage: $0 [--validation] [-- ctest arguments]" >&2; exit 2 ;;
  esac
done
"$root/workflows/setup.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# CTest runs tests side by side, each with its OpenMP threads: with more
# threads than cores, libgomp's default spin-waiting burns the cores the other
# tests need (two copies of one test: 35.8 s spinning, 14.9 s passive).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
exec ctest --test-dir "$build" --output-on-failure -j"${RUBBLE_JOBS:-$(nproc)}" "${select[@]}" "${extra[@]}"
