#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs a campaign or a study on Snakemake (docs/workflows.md).
#   ./workflows/campaign.sh FILE.toml [--out DIR] [--profile local|slurm|PATH] [-- SNAKEMAKE ARGS]
# FILE is a campaign (hydro -> handoff -> nbody -> orbits -> report) or a
# study (a campaign over a grid of scene overrides, gathered in DIR/study.csv).
# The file is checked first; nothing runs if it is wrong. A rerun redoes only
# what changed or did not finish.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ $# -ge 1 ] || { sed -n 3,9p "$0" >&2; exit 2; }
file=$1; shift
out=""; profile="local"; extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --profile) profile=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "campaign.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
/usr/bin/python3 "$root/workflows/campaign.py" check "$file" > /dev/null
kind=campaign
grep -Eq '^\s*\[(study|grid)\]' "$file" && kind=study
[ -n "$out" ] || out="$root/runs/$(basename "$file" .toml)"
# MPI launcher of the sweep: srun under the Slurm profile, mpirun otherwise
# (RUBBLE_MPI overrides; --config on this command line replaces the profile's).
mpi="${RUBBLE_MPI:-mpirun}"
[ "$profile" = slurm ] && [ -z "${RUBBLE_MPI:-}" ] && mpi=srun
[ -d "$profile" ] || profile="$root/workflows/profiles/$profile"
mkdir -p "$out"
exec snakemake -s "$root/workflows/Snakefile" --profile "$profile" --directory "$out" \
  --config "$kind=$(realpath "$file")" "out=$(realpath -m "$out")" "rubble=${RUBBLE:-$root/build/bin/rubble}" "mpi=$mpi" \
  "${extra[@]}"
