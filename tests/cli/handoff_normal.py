#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""handoff_normal.py RUBBLE SCENE OUT_DIR: beta along a given surface normal.
The 45 deg kinetic impactor into the porous half-sphere (coarse: 1 m target
spacing, 2 ms), whose struck face has the outward normal +z. `rubble handoff
--surface-normal 0,0,1` must give beta_n = (p_imp - p_ej) . n_in / (p_imp .
n_in), n_in the inward unit normal, from the same file's impactor and ejecta
momenta, and differ from beta (the ejecta of an oblique impact carry momentum
across the impact axis); without the option beta_n is beta."""
import os
import subprocess
import sys

import h5py
import numpy as np

rubble, scene, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
run = subprocess.run([rubble, "hydro", "run", scene, "--out", os.path.join(out, "hydro"), "--threads", "2",
                      "--set", "bodies.target.spacing=1 m", "--set", "run.end_time=2 ms", "--set", "output.every=2 ms"],
                     capture_output=True, text=True)
if run.returncode != 0:
    sys.exit(f"FAIL: rubble hydro run {scene} exited {run.returncode}: {run.stderr.strip()[-2000:]}")
state = os.path.join(out, "hydro", "state_0001.h5")


def handoff(name, *extra):
    path = os.path.join(out, name)
    # the ejecta boundary at the struck face (3R/8 = 3.75 m from the half-sphere's centre of mass)
    r = subprocess.run([rubble, "handoff", state, "--out", path, "--target-radius", "3.75 m", *extra],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL: rubble handoff {' '.join(extra)} exited {r.returncode}: {r.stderr.strip()}")
    with h5py.File(path, "r") as f:
        return dict(f["MomentumTransfer"].attrs)


default = handoff("default.h5")
if not np.isclose(default["BetaNormal"], default["Beta"], rtol=1e-12):
    sys.exit(f"FAIL: without --surface-normal beta_n {default['BetaNormal']} should equal beta {default['Beta']}")
n = np.array([0.0, 0.0, 1.0])  # the struck face's outward normal, 45 deg from the impact direction
tilted = handoff("tilted.h5", "--surface-normal", "0,0,1")
p, pe = np.array(tilted["ImpactorMomentum"]), np.array(tilted["EjectaMomentum"])
n_in = -n / np.linalg.norm(n)
expected = (p - pe) @ n_in / (p @ n_in)
print(f"beta {tilted['Beta']:.6f}, beta_n along -z {tilted['BetaNormal']:.6f} (expected {expected:.6f})")
if not np.isclose(tilted["BetaNormal"], expected, rtol=1e-12):
    sys.exit(f"FAIL: beta_n {tilted['BetaNormal']} against (p_imp - p_ej).n/(p_imp.n) = {expected}")
if abs(tilted["BetaNormal"] - tilted["Beta"]) < 1e-3:
    sys.exit(f"FAIL: beta_n {tilted['BetaNormal']} should differ from beta {tilted['Beta']} for an oblique impact")
print("handoff --surface-normal: beta_n follows the normal")
