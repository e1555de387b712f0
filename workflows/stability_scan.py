#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Runs every shipped hydro scene briefly at two resolutions and reports
what a stall or a blow-up would show: the smallest time step against the
first one (with its criterion and particle), the energy change (less what
sources deposited), the largest neighbour count, and how far the run got.

  /usr/bin/python3 workflows/stability_scan.py [--rubble PATH] [--out DIR]
      [--wall SECONDS] [--steps N] [--threads T] [--check] [SCENE ...]

Resolutions: the scene as shipped, and every body's spacing doubled
(`coarse`, an eighth of the particles). A run is flagged STALL when its
step fell below 1e-3 of the first step limited by the flow (Courant,
acceleration, smoothing length, energy), ENERGY when the total energy less
the sources' moved by more than 1 % of the energy in play (the largest
total, or the deposited energy), FAILED when rubble exited with an error
(a scene that a coarse spacing leaves with too few particles for its
energy source fails so). --check exits 1 if any run is flagged. docs/hydro.md
("Hard cases") lists what the scan found.
"""
import argparse
import csv
import glob
import math
import os
import re
import subprocess
import sys
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PHYSICAL = {"courant", "acceleration", "smoothing_length", "energy"}


def scenes(given):
    if given:
        return given
    found = sorted(glob.glob(os.path.join(ROOT, "workflows", "scenes", "*.toml")) +
                   glob.glob(os.path.join(ROOT, "workflows", "scenes", "*", "*.toml")))
    return [s for s in found if os.path.basename(s) != "master.toml"]


def coarse_sets(scene):
    """--set arguments doubling every body's spacing."""
    with open(scene, "rb") as f:
        doc = tomllib.load(f)
    sets = []
    for name, body in doc.get("bodies", {}).items():
        spacing = body.get("spacing")
        if spacing is None:
            continue
        m = re.match(r"^\s*([-+0-9.eE]+)\s*(.*)$", str(spacing))
        if not m:
            raise SystemExit(f"{scene}: bodies.{name}.spacing = {spacing!r}: not a number with a unit")
        unit = m.group(2).strip() or "m"
        sets += ["--set", f"bodies.{name}.spacing={2 * float(m.group(1))!r} {unit}"]
    return sets


def summary(out_dir):
    rows = list(csv.DictReader(open(os.path.join(out_dir, "steps.csv"))))
    if not rows:
        return None
    physical = [r for r in rows if r["criterion"] in PHYSICAL]
    first = float(physical[0]["dt"]) if physical else float("nan")
    low = min(physical, key=lambda r: float(r["dt"])) if physical else None
    energy = [float(r["total_energy"]) - float(r["deposited_energy"]) for r in rows]
    # The energy in play: the largest total, or what the sources brought.
    scale = max(max(abs(float(r["total_energy"])), float(r["deposited_energy"])) for r in rows) or 1.0
    most = max(int(r["neighbours_max"]) for r in rows) if "neighbours_max" in rows[0] else -1
    return {
        "steps": len(rows),
        "time": float(rows[-1]["time"]),
        "first_dt": first,
        "min_dt": float(low["dt"]) if low else float("nan"),
        "criterion": low["criterion"] if low else "-",
        "particle": low["limiting_particle_id"] if low else "-",
        "energy": (energy[-1] - energy[0]) / scale,
        "neighbours": most,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenes", nargs="*")
    ap.add_argument("--rubble", default=os.path.join(ROOT, "build", "bin", "rubble"))
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "stability_scan"))
    ap.add_argument("--wall", type=float, default=60.0, help="wall-time limit of each run [s]")
    ap.add_argument("--steps", type=int, default=2000, help="step limit of each run")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--check", action="store_true", help="exit 1 if any run is flagged")
    a = ap.parse_args()
    print(f"{'scene':<40} {'resolution':<8} {'steps':>6} {'t reached':>10} {'dt min/first':>12} "
          f"{'criterion':<16} {'particle':>8} {'energy':>9} {'most nb':>7}  flags")
    flagged = 0
    for scene in scenes(a.scenes):
        name = os.path.relpath(scene, os.path.join(ROOT, "workflows", "scenes"))
        for resolution, extra in (("shipped", []), ("coarse", coarse_sets(scene))):
            out = os.path.join(a.out, name.replace("/", "_").removesuffix(".toml") + "_" + resolution)
            cmd = [a.rubble, "hydro", "run", scene, "--out", out, "--threads", str(a.threads), "--set",
                   f"run.max_wall_time={a.wall} s", "--set", f"run.max_steps={a.steps}"] + extra
            r = subprocess.run(cmd, capture_output=True, text=True)
            s = summary(out) if os.path.exists(os.path.join(out, "steps.csv")) else None
            flags = []
            if r.returncode not in (0, 130):
                flags.append("FAILED")
            if s is None:
                print(f"{name:<40} {resolution:<8} no steps; {r.stderr.strip().splitlines()[-1:]}  FAILED")
                flagged += 1
                continue
            ratio = s["min_dt"] / s["first_dt"]
            if ratio < 1e-3:
                flags.append("STALL")
            if not math.isfinite(s["energy"]) or abs(s["energy"]) > 1e-2:
                flags.append("ENERGY")
            flagged += bool(flags)
            print(f"{name:<40} {resolution:<8} {s['steps']:>6} {s['time']:>10.3e} {ratio:>12.2e} "
                  f"{s['criterion']:<16} {s['particle']:>8} {s['energy']:>+9.2e} {s['neighbours']:>7}  "
                  f"{' '.join(flags)}", flush=True)
            if "FAILED" in flags:
                print("    " + "\n    ".join(r.stderr.strip().splitlines()[-3:]))
    print(f"{flagged} run(s) flagged")
    return 1 if a.check and flagged else 0


if __name__ == "__main__":
    sys.exit(main())
