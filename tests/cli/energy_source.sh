#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# energy_source.sh RUBBLE SCENES WORKDIR: a subsurface source deposits exactly
# the requested energy (to round-off), none before its start, at a constant
# rate over its rise time, and the budget (total - deposited) closes; a
# standoff device deposits the intercepted neutron yield it reports, on the
# same schedule, and leaves the far side untouched; a burst
# in porous rock that reaches Tillotson's expanded regime runs stably to the
# end; a surface payload behind a penetrator keeps the same schedule; a
# restart after a subsurface or surface source's end counts its energy; bad
# source keys are clear errors.
set -euo pipefail
rubble=$1; scenes=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
"$rubble" hydro run "$scenes/subsurface_burst.toml" --out "$work/burst" > "$work/burst.log" 2>&1 || { tail -20 "$work/burst.log"; exit 1; }
grep -q "energy source 'burst': subsurface sphere of radius 0.8 m at (0, 0, 1.5) m, 1e+09 J" "$work/burst.log" || { cat "$work/burst.log"; exit 1; }
# schedule STEPS_CSV ENERGY START RISE: the deposited energy in steps.csv is
# none before the start, linear over the rise and all of ENERGY after, to
# round-off, the steps resolve the rise (20 or more limited by the source),
# and the budget closes (total - deposited constant to 1e-3 of the deposit).
schedule() {
  /usr/bin/python3 - "$@" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
E, t0, tau = (float(a) for a in sys.argv[2:5])
e0 = float(rows[0]["total_energy"]) - float(rows[0]["deposited_energy"])
for r in rows:
    t, dep = float(r["time"]), float(r["deposited_energy"])
    want = E * min(max((t - t0) / tau, 0.0), 1.0)
    assert abs(dep - want) <= 1e-12 * E, f"t = {t}: deposited {dep}, expected {want}"
    err = abs(float(r["total_energy"]) - dep - e0)
    assert err <= 1e-3 * E, f"t = {t}: total - deposited moved by {err} J ({err / E:.2e} of the deposit)"
last = float(rows[-1]["deposited_energy"])
assert abs(last - E) <= 1e-12 * E, f"deposited {last} J, expected {E} J"
n_src = sum(r["criterion"] == "energy_source" for r in rows)
assert n_src >= 20, f"only {n_src} steps limited by the source: the rise is not resolved"
worst = max(abs(float(r["total_energy"]) - float(r["deposited_energy"]) - e0) for r in rows) / E
print(f"deposited {last!r} J of {E} J on schedule; budget within {worst:.1e} of it")
PY
}
schedule "$work/burst/steps.csv" 1e9 2e-5 1e-4
# restarted_deposit SCENE DIR ENERGY: a restart of SCENE from DIR's state at
# 0.2 ms (after the source's end) counts the source's whole energy as deposited.
restarted_deposit() {
  "$rubble" hydro run "$1" --out "$2_restart" --restart "$2/state_0001.h5" > "$2_restart.log" 2>&1 \
    || { tail -20 "$2_restart.log"; exit 1; }
  /usr/bin/python3 - "$2_restart/steps.csv" "$3" "$2/steps.csv" <<'PY'
import csv, sys
header = open(sys.argv[3]).readline().strip().split(",")  # a restart's steps.csv continues the original's
rows = list(csv.DictReader(open(sys.argv[1]), fieldnames=header))
E = float(sys.argv[2])
assert rows and all(abs(float(r["deposited_energy"]) - E) <= 1e-12 * E for r in rows), "restart lost the deposit"
PY
}
restarted_deposit "$scenes/subsurface_burst.toml" "$work/burst" 1e9
# A surface source: a penetrator at 3 km/s, its 1e9 J payload into it and
# the rock within 1 m of it from 0.02 ms; the schedule as above, and a
# restart after its end counts it.
{ sed -n '1,/^\[sources.burst\]/p' "$scenes/subsurface_burst.toml" | sed '$d'
  cat <<'TOML'
[bodies.probe]
shape = "sphere"
radius = "0.4 m"
material = "aluminium"
spacing = "0.2 m"

[bodies.probe.impact]
target = "target"
speed = "3 km/s"
gap = "0.01 m"

[sources.payload]
type = "surface"
penetrator = "probe"
radius = "1 m"
energy = "1e9 J"
start = "0.02 ms"
rise_time = "0.1 ms"
TOML
} > "$work/payload.toml"
"$rubble" hydro run "$work/payload.toml" --out "$work/payload" > "$work/payload.log" 2>&1 || { tail -20 "$work/payload.log"; exit 1; }
schedule "$work/payload/steps.csv" 1e9 2e-5 1e-4
restarted_deposit "$work/payload.toml" "$work/payload" 1e9
# A standoff device: the deposit is the intercepted neutron yield the log reports, to round-off, on
# schedule; the budget closes; the far half of the sphere is untouched.
"$rubble" hydro run "$scenes/standoff_burst.toml" --out "$work/standoff" > "$work/standoff.log" 2>&1 || { tail -20 "$work/standoff.log"; exit 1; }
dep=$(sed -n "s/.*energy source 'device': standoff device.* J (1 kt TNT), \([0-9.e+-]*\) J deposited into.*/\1/p" "$work/standoff.log")
[ -n "$dep" ] || { cat "$work/standoff.log"; exit 1; }
schedule "$work/standoff/steps.csv" "$dep" 5e-6 1e-5
/usr/bin/python3 - "$work/standoff" "$dep" <<'PY'
import glob, sys
import h5py, numpy as np
E = float(sys.argv[2])
yield_j = 4.184e12
assert 0.001 * yield_j < E < 0.1 * yield_j, f"deposit {E} J is not a plausible intercepted neutron fraction of 1 kt"
last = sorted(glob.glob(sys.argv[1] + "/state_*.h5"))[-1]
with h5py.File(last) as f:
    p = f["PartType0"]
    z, u = p["Coordinates"][:, 2], p["InternalEnergy"][:]
    assert np.isfinite(u).all()
    far, near = u[z < 0].max(), u[z > 2.5].max()
    # the lattice's surface settles and heats itself by ~1e-2 J/kg: the far side stays below 1e-6 of the deposit's heat
    assert near > 0 and far < 1e-6 * near, f"far side {far} J/kg against the facing side's {near} J/kg"
print(f"standoff: deposited {E:.6g} J ({E / yield_j:.4f} of the yield) on schedule; far side {far:.2g} J/kg "
      f"against the facing side's {near:.3g} J/kg")
PY
"$rubble" hydro run "$scenes/porous_vaporising_burst.toml" --out "$work/vapour" > "$work/vapour.log" 2>&1 || { tail -20 "$work/vapour.log"; exit 1; }
/usr/bin/python3 - "$work/vapour" <<'PY'
import glob, sys
import h5py, numpy as np
last = sorted(glob.glob(sys.argv[1] + "/state_*.h5"))[-1]
with h5py.File(last) as f:
    t = f["Header"].attrs["Time"]
    p = f["PartType0"]
    u, rho = p["InternalEnergy"][:], p["Density"][:]
    mat = f["Materials/rock"].attrs
    assert abs(t - 3e-4) < 1e-12, f"the run stopped at {t}"
    for name in ("Coordinates", "Velocities", "Density", "InternalEnergy", "Pressure"):
        assert np.isfinite(p[name][:]).all(), f"{name} not finite"
    hot = (u > mat["E_cv"]) & (rho < mat["rho0"])
    assert hot.any(), f"no particle reached the expanded regime (max u {u.max():.3g} J/kg, E_cv {mat['E_cv']:.3g})"
    print(f"{hot.sum()} particles in Tillotson's expanded regime at t = {t} s; max u {u.max():.3g} J/kg")
PY
# The same burst followed to 3 ms with h held at 0.8 m: the vapour leaves its
# neighbours and its densities fall to the floor m W(0, h) (the kernel sum of
# a lone particle; without it they pass through zero before 1 ms); the run
# finishes, and the budget closes.
"$rubble" hydro run "$scenes/porous_vaporising_burst.toml" --out "$work/vapour_late" --set "run.end_time=3 ms" \
  --set "output.every=1.5 ms" --set "numerics.h_max=0.8 m" > "$work/vapour_late.log" 2>&1 \
  || { tail -20 "$work/vapour_late.log"; exit 1; }
/usr/bin/python3 - "$work/vapour_late" <<'PY'
import csv, glob, math, sys
import h5py, numpy as np
d = sys.argv[1]
with h5py.File(sorted(glob.glob(d + "/state_*.h5"))[-1]) as f:
    t = f["Header"].attrs["Time"]
    p = f["PartType0"]
    m, h, rho = p["Masses"][:], p["SmoothingLength"][:], p["Density"][:]
    assert abs(t - 3e-3) < 1e-12, f"the run stopped at {t}"
    for name in ("Coordinates", "Velocities", "Density", "InternalEnergy", "Pressure"):
        assert np.isfinite(p[name][:]).all(), f"{name} not finite"
floor = m * 21 / (16 * math.pi) / h**3  # m W(0, h) of the default kernel (Wendland C2)
ratio = rho / floor
assert ratio.min() > 1 - 1e-9, f"density below the floor: {ratio.min()}"
held = int((ratio < 1 + 1e-6).sum())
assert held > 0, "no particle reached the floor: the case does not test it"
rows = list(csv.DictReader(open(d + "/steps.csv")))
e0 = float(rows[0]["total_energy"]) - float(rows[0]["deposited_energy"])
E = float(rows[-1]["deposited_energy"])
worst = max(abs(float(r["total_energy"]) - float(r["deposited_energy"]) - e0) for r in rows) / E
assert worst < 1e-3, f"budget off by {worst:.2e} of the deposit"
print(f"vapour to 3 ms: {held} particles held at the density floor, budget within {worst:.1e} of the deposit")
PY
bad() {  # bad KEY=VALUE... EXPECTED: a scene with these source keys is refused with that message
  local expect=$1; shift
  { sed -n '1,/^\[sources.burst\]/p' "$scenes/subsurface_burst.toml" | sed '$d'; echo "[sources.burst]"; printf '%s\n' "$@"; } > "$work/bad.toml"
  if "$rubble" hydro init "$work/bad.toml" --out "$work/bad.h5" > "$work/bad.log" 2>&1; then echo "accepted: $*"; exit 1; fi
  grep -q -- "$expect" "$work/bad.log" || { echo "expected '$expect' for: $*"; cat "$work/bad.log"; exit 1; }
}
bad "penetrator" 'type = "surface"' 'energy = "1 kt"' 'rise_time = "1 us"' 'radius = "1 m"'
bad "no body 'probe'" 'type = "surface"' 'energy = "1 kt"' 'rise_time = "1 us"' 'radius = "1 m"' 'penetrator = "probe"'
bad "distance" 'type = "standoff"' 'energy = "1 kt"' 'rise_time = "1 us"' 'body = "target"'
bad "radius" 'type = "subsurface"' 'energy = "1 kt"' 'rise_time = "1 us"' 'center = ["0 m", "0 m", "0 m"]'
bad "no body 'moon'" 'type = "subsurface"' 'radius = "1 m"' 'energy = "1 kt"' 'rise_time = "1 us"' 'body = "moon"' 'depth = "1 m"'
bad "must end by run.end_time" 'type = "subsurface"' 'radius = "1 m"' 'energy = "1 kt"' 'rise_time = "1 s"' 'center = ["0 m", "0 m", "0 m"]'
# A source that would heat fewer than 8 particles is refused when it starts.
if "$rubble" hydro run "$scenes/subsurface_burst.toml" --out "$work/few" --set "sources.burst.radius=0.3 m" > "$work/few.log" 2>&1; then
  echo "a source into a handful of particles was accepted"; exit 1
fi
grep -q "only [0-9]* particles receive its energy" "$work/few.log" || { cat "$work/few.log"; exit 1; }
echo "energy_source: requested energy deposited to round-off on schedule; budget closes; vapour regime stable to 3 ms; bad keys refused"
