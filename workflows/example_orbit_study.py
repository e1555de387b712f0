#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Where the approach-asymptote optimum of ADRC n.d.'s example orbit comes
from: the cost map over several cloud realisations, against the linear
(Clohessy-Wiltshire) map of a push onto the B-plane.

ADRC n.d. (section V.B) finds for the orbit a = 0.968 au, e = 0.0242,
i = 7.309 deg, disrupted 15 days before impact, that pushes normal to the
orbit plane are to be avoided and optima lie near the velocity direction.
This script runs `rubble orbits sweep` on workflows/orbits/example_orbit.toml
with each seed of --seeds (each a new draw of the parametric cloud), and
computes, from the nominal orbit's and Earth's states at the epoch (`rubble
orbits disperse`), the relative velocity v_inf in the LVLH frame and the
B-plane shift per unit push, |P Phi u| / T, for each push direction u
(Phi: the Clohessy-Wiltshire position response to a velocity impulse after
the lead time T; P: the projection normal to v_inf). A push whose
displacement runs along v_inf only changes the arrival time.

  example_orbit_study.py [--seeds 1,2,3,4,5] [--config FILE] [--out DIR]
      [--rubble PATH] [--record CASE] [--check]

Asserted with --check, for every seed: the worst grid cell within 30 deg of
the orbit normal (the linear map's blind direction is 8.7 deg from it), the
optimum within 15 deg of the orbit plane (where the linear map's reach is
within 4 % of its largest), and within --largest-off of the direction of
the largest reach (either way: the map is linear). Reported: the optima's
azimuths and values, and the along-track push's cost against them.
"""
import argparse
import csv
import math
import os
import re
import subprocess
import sys

import h5py
import numpy as np

from validation_checks import Checks, write_csv

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
MU_SUN = 1.32712440018e20  # m^3/s^2
AU = 1.495978707e11  # m


def lvlh_push_map(rubble, cfg, out):
    """v_inf in LVLH (radial, along-track, normal) and the B-plane shift per
    unit push and lead time for the config's orbit (linear theory)."""
    a = float(re.search(r"^a_au = \[([0-9.e+-]+)\]", cfg, re.M).group(1))
    e = float(re.search(r"^e = \[([0-9.e+-]+)\]", cfg, re.M).group(1))
    i = float(re.search(r"^i_deg = \[([0-9.e+-]+)\]", cfg, re.M).group(1))
    epoch = re.search(r'^epoch = "([^"]+)"', cfg, re.M).group(1)
    lead = re.search(r'^lead_times = \["([^"]+)"\]', cfg, re.M).group(1)
    branch = re.search(r'^branch = "([^"]+)"', cfg, re.M).group(1)
    node = re.search(r'^node = "([^"]+)"', cfg, re.M).group(1)
    path = os.path.join(out, "nominal.h5")
    cmd = [rubble, "orbits", "disperse", "--a", str(a), "--e", str(e), "--i", str(i), "--epoch", epoch,
           "--branch", branch, "--node", node, "--lead-time", lead.replace(" ", ""),
           "--cloud", "count=10,speed=1 m/s,sigma=0.1,cone=10,rmin=1 m,rmax=2 m,slope=2.5,density=2000",
           "--out", path]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"example_orbit_study.py: {' '.join(cmd)} failed:\n{r.stdout}{r.stderr}")
    with h5py.File(path) as f:
        at = f["Debris"].attrs
        nominal, earth, lead_s = np.array(at["NominalStateAtEpoch"]), np.array(at["EarthStateAtEpoch"]), float(
            at["LeadTime"])
    rv, vv = nominal[:3], nominal[3:]
    vinf = vv - earth[3:]
    rh = rv / np.linalg.norm(rv)
    hh = np.cross(rv, vv)
    hh /= np.linalg.norm(hh)
    th = np.cross(hh, rh)
    w = np.array([vinf @ rh, vinf @ th, vinf @ hh]) / np.linalg.norm(vinf)
    n = math.sqrt(MU_SUN / (a * AU) ** 3)
    nt = n * lead_s
    phi = np.array([[math.sin(nt), 2 * (1 - math.cos(nt)), 0],
                    [-2 * (1 - math.cos(nt)), 4 * math.sin(nt) - 3 * nt, 0],
                    [0, 0, math.sin(nt)]]) / n
    shift = (np.eye(3) - np.outer(w, w)) @ phi / lead_s
    return w, float(np.linalg.norm(vinf)), shift, nt


def direction(az, el):
    az, el = math.radians(az), math.radians(el)
    return np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", default="1,2,3,4,5", help="cloud seeds (comma-separated)")
    ap.add_argument("--config", default=os.path.join(ROOT, "workflows", "orbits", "example_orbit.toml"))
    ap.add_argument("--out", default="example_orbit_study")
    ap.add_argument("--rubble", default=os.path.join(ROOT, "build", "bin", "rubble"))
    ap.add_argument("--largest-off", type=float, default=34.0,
                    help="asserted: each optimum within this angle (deg) of the linear map's direction of largest "
                         "reach, either way (1.5 x the 22.6 deg measured over seeds 1-5)")
    ap.add_argument("--record", help="validation case name: write $RUBBLE_VALIDATION_RECORDS/CASE.json")
    ap.add_argument("--check", action="store_true", help="exit 1 when an asserted comparison fails")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    cfg = open(a.config).read()
    if not re.search(r"^seed = \d+", cfg, re.M):
        sys.exit(f"example_orbit_study.py: {a.config}: no top-level 'seed = N' line to vary")

    w, vinf, shift, nt = lvlh_push_map(a.rubble, cfg, a.out)
    normal_angle = math.degrees(math.acos(abs(w[2])))
    reach = lambda az, el: float(np.linalg.norm(shift @ direction(az, el)))
    in_plane = [reach(az, 0.0) for az in range(0, 360, 1)]
    _, s, vt = np.linalg.svd(shift)
    blind = vt[2] if vt[2][2] >= 0 else -vt[2]
    best_u = vt[0]
    best_az = math.degrees(math.atan2(best_u[1], best_u[0])) % 360
    best_el = math.degrees(math.asin(max(-1.0, min(1.0, best_u[2]))))
    blind_from_normal = math.degrees(math.acos(min(1.0, blind[2])))
    print(f"v_inf = {vinf:.1f} m/s, LVLH (radial, along-track, normal) = ({w[0]:+.4f}, {w[1]:+.4f}, {w[2]:+.4f}): "
          f"{normal_angle:.1f} deg from the orbit normal; n T = {nt:.3f}")
    print(f"B-plane shift per push x lead time: in the orbit plane {min(in_plane):.3f}-{max(in_plane):.3f} "
          f"(along-track {reach(90, 0):.3f}), normal to it {reach(0, 90):.3f}; largest {s[0]:.3f} at "
          f"({best_az:.1f}, {best_el:.1f}) deg or its opposite; blind direction {blind_from_normal:.1f} deg from the "
          f"normal")

    rows = []
    for seed in (int(x) for x in a.seeds.split(",")):
        d = os.path.join(a.out, f"seed{seed}")
        path = os.path.join(a.out, f"seed{seed}.toml")
        with open(path, "w") as f:
            f.write(re.sub(r"^seed = \d+", f"seed = {seed}", cfg, count=1, flags=re.M))
        r = subprocess.run([a.rubble, "orbits", "sweep", path, "--out", d, "--fresh"], capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"example_orbit_study.py: rubble orbits sweep {path} failed:\n{r.stdout}{r.stderr}")
        row = next(csv.DictReader(open(os.path.join(d, "sweep.csv"))))
        cells = list(csv.DictReader(open(os.path.join(d, "maps", "task_000000.csv"))))
        plane = [float(c["impacting_mass_fraction"]) for c in cells if abs(float(c["elevation_deg"])) < 10]
        pole = [float(c["impacting_mass_fraction"]) for c in cells if abs(float(c["elevation_deg"])) > 60]
        rows.append({"seed": seed, "best_azimuth_deg": float(row["best_azimuth_deg"]),
                     "best_elevation_deg": float(row["best_elevation_deg"]),
                     "best_fraction": float(row["best_fraction"]), "worst_azimuth_deg": float(row["worst_azimuth_deg"]),
                     "worst_elevation_deg": float(row["worst_elevation_deg"]),
                     "worst_fraction": float(row["worst_fraction"]),
                     "along_track_fraction": float(row["along_track_fraction"]),
                     "in_plane_mean": float(np.mean(plane)), "normal_mean": float(np.mean(pole))})
    write_csv(os.path.join(a.out, "seeds.csv"), rows)
    print(f"{'seed':>4} {'best (az, el)':>16} {'best':>7} {'worst (az, el)':>16} {'worst':>7} {'along':>7} "
          f"{'plane':>7} {'normal':>7}")
    for r in rows:
        print(f"{r['seed']:4d} ({r['best_azimuth_deg']:6.1f}, {r['best_elevation_deg']:5.1f}) {r['best_fraction']:7.4f} "
              f"({r['worst_azimuth_deg']:6.1f}, {r['worst_elevation_deg']:5.1f}) {r['worst_fraction']:7.4f} "
              f"{r['along_track_fraction']:7.4f} {r['in_plane_mean']:7.4f} {r['normal_mean']:7.4f}")

    checks = Checks()
    check = checks.add

    check("v_inf's angle to the orbit normal (deg)", normal_angle, "linear theory:", "(reported)", None)
    check("B-plane reach of in-plane pushes, smallest over largest", min(in_plane) / max(in_plane), "linear theory:",
          "(reported)", None)
    check("B-plane reach of a normal push over the largest in-plane", reach(0, 90) / max(in_plane), "linear theory:",
          "(reported)", None)
    for r in rows:
        worst_from_normal = 90 - abs(r["worst_elevation_deg"])
        check(f"seed {r['seed']}: worst cell's angle to the orbit normal (deg)", worst_from_normal,
              "ADRC n.d.: pushes normal to the plane are worst;", "< 30", worst_from_normal < 30)
        check(f"seed {r['seed']}: optimum's angle to the orbit plane (deg)", abs(r["best_elevation_deg"]),
              "ADRC n.d.: optima near the velocity, in the plane;", "< 15", abs(r["best_elevation_deg"]) < 15)
        off = math.degrees(math.acos(min(1.0, abs(direction(r["best_azimuth_deg"], r["best_elevation_deg"]) @ best_u))))
        check(f"seed {r['seed']}: optimum's angle to the linear map's largest reach, either way (deg)", off,
              "measured:", f"< {a.largest_off:g}", off < a.largest_off)
        check(f"seed {r['seed']}: optimum's azimuth (deg)", r["best_azimuth_deg"], "", "(reported)", None)
        check(f"seed {r['seed']}: along-track push's cost over the optimum's", r["along_track_fraction"] /
              r["best_fraction"], "", "(reported)", None)
    best = [r["best_fraction"] for r in rows]
    along = [r["along_track_fraction"] for r in rows]
    print(f"optimum {np.mean(best):.3f} ± {np.std(best, ddof=1) if len(best) > 1 else 0:.3f} over the seeds, the "
          f"along-track push {np.mean(along):.3f} ± {np.std(along, ddof=1) if len(along) > 1 else 0:.3f}; optimum "
          f"azimuths {', '.join('%.0f' % r['best_azimuth_deg'] for r in rows)} deg")
    checks.write(a.record, f"{len(rows)} cloud draws of 10,000 fragments, 15 deg grid and simplex")
    checks.finish(a.check)


if __name__ == "__main__":
    main()
