#!/usr/bin/env /usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The colliding rings of examples/colliding_rings: do they rebound intact?

Gray, Monaghan & Swift (2001): two elastic rings meeting at +-0.059 c0
bounce off each other and separate whole when the tensile instability is
held off (Monaghan 2000's artificial stress); without it they stick and
throw particles off. For each state this prints the rings' separation speed
(the difference of their mean x velocities over twice the approach speed:
-1 at the start) and the largest distance of a particle from its ring's
centroid in the x-y plane, in outer radii. --check asserts, at the last
state (10 ms), what the verification test
Strength.CollidingRingsReboundIntactWithArtificialStress asserts: a
separation speed above 0.25 and no particle beyond 1.25 outer radii (the
same run measures 0.34 and 1.22 with the artificial stress, 0.06 and 1.65
without it). Draws the particles at every output time.

Usage: plot.py RUN_DIR [--png FILE] [--check]
"""
import argparse
import glob
import os
import sys

import h5py
import numpy as np

R_OUT = 0.04  # m
SPEED = 6.9531  # m/s, each ring's initial speed (colliding_rings.toml)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--png", help="write the figure here (default RUN_DIR/colliding_rings.png)")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    states = sorted(glob.glob(os.path.join(args.run_dir, "state_*.h5")))
    if not states:
        print(f"plot.py: no state_*.h5 in {args.run_dir}: run rubble hydro run "
              "examples/colliding_rings/colliding_rings.toml first", file=sys.stderr)
        return 2
    results = []
    for path in states:
        with h5py.File(path, "r") as f:
            t = float(f["Header"].attrs["Time"])
            x = f["PartType0/Coordinates"][()]
            vx = f["PartType0/Velocities"][()][:, 0]
            m = f["PartType0/Masses"][()]
            body = f["PartType0/BodyIDs"][()]
        if set(np.unique(body)) != {0, 1}:
            print(f"plot.py: {path} should hold two bodies (BodyIDs 0 and 1)", file=sys.stderr)
            return 2
        cx = [np.average(x[body == b, :2], axis=0, weights=m[body == b]) for b in (0, 1)]
        v = [np.average(vx[body == b], weights=m[body == b]) for b in (0, 1)]
        separation = (v[1] - v[0]) / (2 * SPEED)
        reach = max(np.hypot(*(x[body == b, :2] - cx[b]).T).max() for b in (0, 1)) / R_OUT
        results.append((t, x, body, separation, reach))
        print(f"t = {1e3 * t:5.2f} ms: separation speed {separation:+.3f} of the approach speed, "
              f"largest radius {reach:.3f} outer radii")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, len(results), figsize=(2.2 * len(results), 2.6), sharey=True)
        for ax, (t, x, body, _, _) in zip(np.atleast_1d(axes), results):
            for b, colour in ((0, "tab:blue"), (1, "tab:orange")):
                sel = body == b
                ax.plot(100 * x[sel, 0], 100 * x[sel, 1], ".", ms=0.8, color=colour)
            ax.set_aspect("equal")
            ax.set_xlim(-10, 10)
            ax.set_ylim(-6, 6)
            ax.set_title(f"t = {1e3 * t:.1f} ms", fontsize=8)
            ax.set_xlabel("x [cm]", fontsize=8)
        np.atleast_1d(axes)[0].set_ylabel("y [cm]", fontsize=8)
        fig.suptitle("Colliding elastic rings with artificial stress (Gray, Monaghan & Swift 2001)", fontsize=9)
        png = args.png or os.path.join(args.run_dir, "colliding_rings.png")
        fig.tight_layout()
        fig.savefig(png, dpi=130)
        print(f"wrote {png}")
    except ImportError:
        print("plot.py: matplotlib is not installed; no figure (apt-get install python3-matplotlib)")
    if args.check:
        t, _, _, separation, reach = results[-1]
        ok = True
        if not separation > 0.25:
            print(f"FAIL: t = {1e3 * t:.2f} ms: separation speed {separation:.3f} is not above 0.25 "
                  "of the approach speed (the rings did not rebound)")
            ok = False
        if not reach < 1.25:
            print(f"FAIL: t = {1e3 * t:.2f} ms: a particle is {reach:.3f} outer radii from its ring's centre "
                  "(more than 1.25: the ring came apart)")
            ok = False
        if not ok:
            return 1
        print(f"the rings rebound (separation {separation:.2f} > 0.25) and stay intact ({reach:.2f} < 1.25 radii)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
