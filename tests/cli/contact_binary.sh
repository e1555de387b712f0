#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# contact_binary.sh RUBBLE SCENES WORKDIR: the three energy sources of
# ADRC n.d. on its contact-binary target (workflows/scenes/contact_binary/), a short
# run each at a coarse resolution, stable (finished, finite). Printed per
# case: particles, steps, the energy deposited against what the source asks
# for (subsurface, surface: 80 kt; standoff: 10 % of the yield times the
# intercepted solid angle), the budget (total - deposited, drift over the run
# relative to the deposit), and the target's mass-weighted speed distribution
# about its centre of mass (mode of a log histogram, median, 90th percentile;
# ADRC n.d.: the subsurface burst's fragment speeds peak at 20-70 m/s), and the
# lowest specific internal energy (a cold solid's is ~0, slightly negative in
# tension; without the energy step limit the surface case's penetrator plasma
# went to -2e9 J/kg).
#   subsurface, standoff: target spacing 2 m, to 20 ms
#   surface: target 1 m, penetrator 0.5 m (its 1 m x 1.5 m body needs it), to 0.2 ms
# Validation label: the figures go to docs/scenes.md.
set -euo pipefail
rubble=$1; scenes=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
printf '%-11s %9s %6s %8s %12s %10s %9s %9s %9s %10s\n' case particles steps wall_s deposit/ask budget mode_m/s median p90 min_u_J/kg
for c in subsurface standoff surface; do
  case $c in
    surface) set_args=(--set "bodies.target.spacing=1 m" --set "bodies.penetrator.spacing=0.5 m" --set "run.end_time=0.2 ms" --set "output.every=0.1 ms");;
    *) set_args=(--set "bodies.target.spacing=2 m" --set "run.end_time=20 ms" --set "output.every=10 ms");;
  esac
  start=$(date +%s)
  "$rubble" hydro run "$scenes/$c.toml" --out "$work/$c" "${set_args[@]}" > "$work/$c.log" 2>&1 \
    || { tail -20 "$work/$c.log"; exit 1; }
  wall=$(( $(date +%s) - start ))
  /usr/bin/python3 - "$work/$c" "$c" "$wall" "$work/$c.log" "$scenes/../.." <<'PY'
import csv, glob, re, sys
import h5py, numpy as np
d, name, wall, log, workflows = sys.argv[1:6]
sys.path.insert(0, workflows)
from contact_binary_speeds import summary  # the validation case's speed distribution
kt = 4.184e12
with h5py.File(sorted(glob.glob(d + "/state_*.h5"))[-1]) as f:
    p = f["PartType0"]
    for k in ("Coordinates", "Velocities", "Density", "InternalEnergy", "Pressure"):
        assert np.isfinite(p[k][:]).all(), f"{name}: {k} not finite"
    m, v, body, u = p["Masses"][:], p["Velocities"][:], p["BodyIDs"][:], p["InternalEnergy"][:]
rows = list(csv.DictReader(open(d + "/steps.csv")))
deposited = float(rows[-1]["deposited_energy"])
if name == "standoff":
    line = [l for l in open(log) if "standoff device" in l][0]
    intercepted = float(re.search(r"intercepted ([0-9.e+-]+) of the yield", line).group(1))
    ask = 0.1 * 80 * kt * intercepted  # the logged fraction has 6 digits
    reported = float(re.search(r"([0-9.e+-]+) J deposited into", line).group(1))
    assert abs(deposited / reported - 1) < 1e-12, f"{name}: deposited {deposited} J, reported {reported} J"
    assert abs(deposited / ask - 1) < 1e-5, f"{name}: deposited {deposited} J, asked for {ask} J"
else:
    ask = 80 * kt
    assert abs(deposited / ask - 1) < 1e-12, f"{name}: deposited {deposited} J, asked for {ask} J"
e0 = float(rows[0]["total_energy"]) - float(rows[0]["deposited_energy"])
budget = (float(rows[-1]["total_energy"]) - deposited - e0) / deposited
target = body == body.max()  # bodies are numbered alphabetically: "target" after "penetrator"
mt, vt = m[target], v[target]
vc = vt - (mt[:, None] * vt).sum(0) / mt.sum()
dist = summary(np.linalg.norm(vc, axis=1), mt)
mode, median, p90 = dist["mode_m_s"], dist["median_m_s"], dist["p90_m_s"]
print(f"{name:<11} {len(m):9d} {len(rows):6d} {int(wall):8d} {deposited / ask:12.7f} {budget:+10.1e} {mode:9.1f} "
      f"{median:9.1f} {p90:9.1f} {u.min():10.2e}")
PY
done
