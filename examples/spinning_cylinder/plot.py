#!/usr/bin/env /usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The spinning cylinder of examples/spinning_cylinder against its equilibrium.

A long elastic cylinder (radius R = 1 m, periodic along z) spinning at
omega = 20 rad/s about its axis, started in the plane-strain equilibrium of
Timoshenko & Goodier (1970, section 32):
  sigma_r     = rho w^2 (3 - 2 nu)/(8 (1 - nu)) (R^2 - r^2)
  sigma_theta = rho w^2 / (8 (1 - nu)) ((3 - 2 nu) R^2 - (1 + 2 nu) r^2)
must keep these stresses while it turns (the Cartesian components rotate
with the body, the Jaumann terms). For each state this prints, over the
particles with r < 0.75 R (the interior, away from the free surface's
kernel deficit), the rms errors of sigma_r and sigma_theta (sigma = S - P I
from DeviatoricStress and Pressure) in units of the centre stress, and the
rms radial speed in units of omega R (0 for a rigid rotation). --check
asserts at t = 0 that the scene set the equilibrium (errors below 1e-5: the
state file's precision) and at the last state (a quarter turn) the bounds
below, 1.5 times what the run measures on the development machine (3.73e-2,
3.88e-2 and 1.90e-4 at the solid default eta 1.5; the verification test
Strength.SpinningCylinderKeepsTheAnalyticStresses measures the same on the
set-up built in code). Draws sigma_r and sigma_theta against r with the
exact curves.

Usage: plot.py RUN_DIR [--png FILE] [--check]
"""
import argparse
import glob
import os
import sys

import h5py
import numpy as np

R, OMEGA, RHO0 = 1.0, 20.0, 1000.0  # spinning_cylinder.toml
K, MU = 50e6, 25e6
NU = (3 * K - 2 * MU) / (2 * (3 * K + MU))
BOUNDS = {"sigma_r": 0.056, "sigma_theta": 0.058, "radial speed": 2.9e-4}


def exact(r):
    w2 = RHO0 * OMEGA**2
    return (w2 * (3 - 2 * NU) / (8 * (1 - NU)) * (R**2 - r**2),
            w2 / (8 * (1 - NU)) * ((3 - 2 * NU) * R**2 - (1 + 2 * NU) * r**2))


def measure(path):
    with h5py.File(path, "r") as f:
        t = float(f["Header"].attrs["Time"])
        x = f["PartType0/Coordinates"][()]
        v = f["PartType0/Velocities"][()]
        p = f["PartType0/Pressure"][()]
        s = f["PartType0/DeviatoricStress"][()]  # xx yy zz xy xz yz
    r = np.hypot(x[:, 0], x[:, 1])
    c, sn = x[:, 0] / np.where(r > 0, r, 1), x[:, 1] / np.where(r > 0, r, 1)
    sxx, syy, sxy = s[:, 0] - p, s[:, 1] - p, s[:, 3]
    sr = sxx * c * c + syy * sn * sn + 2 * sxy * sn * c
    st = sxx * sn * sn + syy * c * c - 2 * sxy * sn * c
    vr = v[:, 0] * c + v[:, 1] * sn
    inner = r < 0.75 * R
    er, et = exact(r[inner])
    scale = exact(0.0)[0]
    rms = lambda a: float(np.sqrt(np.mean(a**2)))
    errors = {"sigma_r": rms(sr[inner] - er) / scale, "sigma_theta": rms(st[inner] - et) / scale,
              "radial speed": rms(vr[inner]) / (OMEGA * R)}
    return t, r, sr, st, errors


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--png", help="write the figure here (default RUN_DIR/spinning_cylinder.png)")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    states = sorted(glob.glob(os.path.join(args.run_dir, "state_*.h5")))
    if len(states) < 2:
        print(f"plot.py: fewer than two state_*.h5 in {args.run_dir}: run rubble hydro run "
              "examples/spinning_cylinder/spinning_cylinder.toml first", file=sys.stderr)
        return 2
    results = [measure(path) for path in states]
    for t, _, _, _, e in results:
        print(f"t = {1e3 * t:6.2f} ms ({t * OMEGA / (2 * np.pi):.3f} turns): rms error of sigma_r "
              f"{e['sigma_r']:.2e}, sigma_theta {e['sigma_theta']:.2e} of the centre stress; "
              f"rms radial speed {e['radial speed']:.2e} of omega R")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5.5, 3.6))
        rr = np.linspace(0, R, 200)
        er, et = exact(rr)
        ax.plot(rr, er / 1e3, "k-", lw=1, label=r"$\sigma_r$ exact")
        ax.plot(rr, et / 1e3, "k--", lw=1, label=r"$\sigma_\theta$ exact")
        t, r, sr, st, _ = results[-1]
        ax.plot(r, sr / 1e3, ".", ms=1.5, color="tab:blue", label=rf"$\sigma_r$, t = {1e3 * t:.1f} ms")
        ax.plot(r, st / 1e3, ".", ms=1.5, color="tab:orange", label=rf"$\sigma_\theta$, t = {1e3 * t:.1f} ms")
        ax.set_xlabel("r [m]")
        ax.set_ylabel("stress [kPa]")
        ax.set_title("Spinning elastic cylinder after a quarter turn (Timoshenko & Goodier 1970)", fontsize=8)
        ax.legend(fontsize=7)
        fig.tight_layout()
        png = args.png or os.path.join(args.run_dir, "spinning_cylinder.png")
        fig.savefig(png, dpi=130)
        print(f"wrote {png}")
    except ImportError:
        print("plot.py: matplotlib is not installed; no figure (apt-get install python3-matplotlib)")
    if args.check:
        failed = []
        t0, _, _, _, e0 = results[0]
        for key in ("sigma_r", "sigma_theta"):
            if not e0[key] < 1e-5:
                failed.append(f"t = 0: rms error of {key} is {e0[key]:.2e} of the centre stress (not below 1e-5): "
                              "the scene did not start in the spinning equilibrium")
        t, _, _, _, e = results[-1]
        for key, bound in BOUNDS.items():
            if not e[key] < bound:
                failed.append(f"t = {1e3 * t:.2f} ms: rms {key} error {e[key]:.2e} is not below {bound:.2e}")
        for f in failed:
            print("FAIL: " + f)
        if failed:
            return 1
        print(f"the stresses stay on the equilibrium ({e['sigma_r']:.2e}, {e['sigma_theta']:.2e} of the centre "
              f"stress) and the motion a rigid rotation ({e['radial speed']:.2e} of omega R)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
