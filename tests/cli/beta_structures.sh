#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# beta_structures.sh RUBBLE SCENES WORKDIR [SPACING ...]: the four target
# structures of the beta table of Jutzi & Michel 2014 (Michel 2011), in
# workflows/scenes/beta_structures/, run to their end time (20 ms) at each
# target spacing given (default 2 1.5 1 m; the impactor's spacing half of
# it, the two bodies' particle masses 8.5 times apart), each stable
# (finished, finite), with the momentum transfer beta of `rubble handoff` on
# the last state. The target is the most massive body and ejecta count
# beyond the struck flat face, 3R/8 = 11.25 m from the 30 m half-sphere's
# centre of mass (docs/handoff.md). Asserted (the published order of the
# table: pre-shattered highest, macro- and micro-porous lowest) at every
# spacing, and a record for docs/validation.md (workflows/validate.sh) with
# each beta and the change between the two finest spacings. The table's
# values are for the published set-up, not this 30 m target: compared in
# the record, not asserted.
set -euo pipefail
rubble=$1; scenes=$2; work=$3; shift 3
spacings=("$@")
[ ${#spacings[@]} -gt 0 ] || spacings=(2 1.5 1)
rm -rf "$work"; mkdir -p "$work"
printf '%-14s %7s %9s %8s %8s %10s\n' structure spacing particles steps wall_s beta
for sp in "${spacings[@]}"; do
  half=$(/usr/bin/python3 -c "print($sp / 2)")
  for s in pre_shattered micro_porous macro_porous macro_micro; do
    out="$work/${s}_$sp"
    start=$(date +%s)
    "$rubble" hydro run "$scenes/$s.toml" --out "$out" --set "bodies.target.spacing=$sp m" \
      --set "bodies.impactor.spacing=$half m" > "$out.log" 2>&1 \
      || { tail -20 "$out.log"; echo "FAIL: rubble hydro run $s.toml at $sp m (log: $out.log)"; exit 1; }
    wall=$(( $(date +%s) - start ))
    last=$(ls "$out"/state_*.h5 | sort | tail -1)
    "$rubble" handoff "$last" --out "$out/fragments.h5" --target-radius "11.25 m" > "$out/handoff.log" 2>&1 \
      || { tail -20 "$out/handoff.log"; echo "FAIL: rubble handoff $last (log: $out/handoff.log)"; exit 1; }
    /usr/bin/python3 - "$out" "$last" "$s" "$sp" "$wall" <<'PY'
import sys, h5py, numpy as np
d, last, name, sp, wall = sys.argv[1:6]
with h5py.File(last) as f:
    p = f["PartType0"]
    for k in ("Coordinates", "Velocities", "Density", "InternalEnergy"):
        if not np.isfinite(p[k][:]).all():
            sys.exit(f"FAIL: {name} at {sp} m: {k} not finite in {last}")
    n = p["Masses"].shape[0]
with h5py.File(d + "/fragments.h5") as f:
    beta = f["MomentumTransfer"].attrs["Beta"]
steps = sum(1 for _ in open(d + "/steps.csv")) - 1
print(f"{name:<14} {sp:>7} {n:9d} {steps:8d} {wall:>8} {beta:10.4f}")
open(d + "/beta.txt", "w").write(f"{beta!r}\n")
PY
  done
done
/usr/bin/python3 - "$work" "${spacings[@]}" <<'PY'
import json, os, sys
work, spacings = sys.argv[1], sys.argv[2:]
names = ["pre_shattered", "micro_porous", "macro_porous", "macro_micro"]
published = {"pre_shattered": 2.13, "micro_porous": 1.74, "macro_porous": 1.48, "macro_micro": 1.27}
beta = {(n, s): float(open(f"{work}/{n}_{s}/beta.txt").read()) for n in names for s in spacings}
checks, failed = [], []
def check(quantity, measured, bound, ok, reference):
    checks.append({"quantity": quantity, "measured": measured, "reference": reference, "bound": bound, "pass": ok})
    if not ok:
        failed.append(f"{quantity} = {measured:.4g} ({reference} {bound})")
for s in spacings:
    b = [beta[(n, s)] for n in names]
    check(f"pre-shattered beta, the largest of the four, {s} m", b[0], f"> {max(b[1:]):.4g}", b[0] > max(b[1:]),
          "published order:")
    check(f"macro- and micro-porous beta, the smallest, {s} m", b[3], f"< {min(b[:3]):.4g}", b[3] < min(b[:3]),
          "published order:")
for n in names:
    for s in spacings:
        # Not asserted: the set-up is not the table's (reported against it).
        checks.append({"quantity": f"{n.replace('_', '-')} beta, {s} m", "measured": beta[(n, s)],
                       "reference": f"Jutzi & Michel 2014: {published[n]}", "bound": "(another set-up)",
                       "pass": None})
if len(spacings) >= 2:
    a, b = spacings[-2], spacings[-1]
    for n in names:
        change = abs(beta[(n, b)] / beta[(n, a)] - 1)
        checks.append({"quantity": f"{n.replace('_', '-')}: change of beta from {a} to {b} m", "measured": change,
                       "reference": "converged:", "bound": "< 0.1", "pass": None})
rec = os.environ.get("RUBBLE_VALIDATION_RECORDS")
if rec:
    os.makedirs(rec, exist_ok=True)
    tmp = os.path.join(rec, "momentum_transfer.json.tmp")
    json.dump({"case": "momentum_transfer", "resolution": "target spacings " + ", ".join(f"{s} m" for s in spacings),
               "checks": checks}, open(tmp, "w"))
    os.replace(tmp, os.path.join(rec, "momentum_transfer.json"))
if failed:
    sys.exit("FAIL: " + "; ".join(failed))
print("beta_structures: the published order holds at every spacing")
PY
