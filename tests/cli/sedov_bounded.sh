#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The Sedov example at a fine resolution with the neighbour limit
# (numerics.neighbour_limit = 2): the shock radius against the similarity
# solution (examples/sedov/plot.py --check, 5 %), and no neighbour count
# running away. Measured at 96^3 (884,736 particles, 3 min 45 s on the
# 2-core machine): radius +1.0 %, largest count 236 in any step, against
# every other particle without the limit; the bound is 1.5 times that.
# Usage: sedov_bounded.sh RUBBLE PYTHON EXAMPLE_DIR OUT_DIR CELLS
set -euo pipefail
rubble="$1" python="$2" dir="$3" out="$4" cells="$5"
rm -rf "$out"
mkdir -p "$(dirname "$out")"
spacing=$("$python" -c "print(repr(1.0 / $cells))")
"$rubble" hydro run "$dir/sedov.toml" --out "$out" --threads 2 --set "bodies.gas.spacing=$spacing m" \
  --set numerics.neighbour_limit=2 > "$out.log" 2>&1 || {
  tail -20 "$out.log"; echo "FAIL: rubble hydro run $dir/sedov.toml at $cells^3 (log: $out.log)"; exit 1; }
"$python" "$dir/plot.py" "$out" --check --png "$out/plot.png"
"$python" - "$out/steps.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
most = max(int(r["neighbours_max"]) for r in rows)
print(f"largest neighbour count in {len(rows)} steps: {most}")
if most > 354:
    sys.exit(f"FAIL: a particle had {most} neighbours (bound 354, 1.5 times the 236 measured at 96^3)")
PY
