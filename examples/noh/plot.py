#!/usr/bin/env /usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Noh's implosion of examples/noh against the exact solution (Noh 1987).

A cold gas (gamma = 5/3, rho0 = 1) falling in at unit speed: the shock is at
r_s = t/3, the gas behind it at rest at rho = ((gamma+1)/(gamma-1))^3 = 64,
the inflow ahead of it compressed to rho0 (1 + t/r)^2. For each state after
t = 0 this measures
  - the plateau: the mean density of the particles within r_s/2;
  - the shock radius: where the density, in radial bins of 0.01 m, last
    falls through 40 (midway between the inflow's 16 at r_s and the
    plateau's 64);
  - the inflow: the mean |rho/rho_exact - 1| between 1.5 r_s and three
    spacings inside the sphere's surface (at 1 - t), where that holds more
    than 100 particles;
and with --check asserts the plateau and the shock radius at the last
output time and the inflow at every time it is measured, against bounds
(BOUNDS) set from the errors measured at 20 particles per radius (README.md).

Usage: plot.py RUN_DIR [--png FILE] [--check]
"""
import argparse
import glob
import os
import sys

import h5py
import numpy as np

GAMMA = 5.0 / 3.0
PLATEAU = ((GAMMA + 1) / (GAMMA - 1)) ** 3  # 64
SPACING = 0.05  # noh.toml
# --check bounds: 1.5 x the measured errors (README.md); the shock radius's
# measured +5 % plus one 0.01 m bin (5 % of r_s at 0.6 s, the measurement's
# own resolution).
BOUNDS = {"plateau": 0.33, "shock": 0.10, "inflow": 0.009}


def measure(r, rho, t):
    rs = t / 3.0
    plateau = rho[r < 0.5 * rs].mean()
    edges = np.arange(0.0, 1.0 + 1e-9, 0.01)
    k = np.digitize(r, edges) - 1
    mean = np.array([rho[k == b].mean() if np.any(k == b) else 0.0 for b in range(len(edges) - 1)])
    above = np.nonzero(mean > 0.5 * (16.0 + PLATEAU))[0]
    shock = edges[above[-1] + 1] if len(above) else 0.0
    pre = (r > 1.5 * rs) & (r < 1.0 - t - 3 * SPACING)
    inflow = np.mean(np.abs(rho[pre] / (1.0 + t / r[pre]) ** 2 - 1.0)) if np.count_nonzero(pre) > 100 else None
    return plateau, shock, inflow


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--png", help="write the figure here (default RUN_DIR/noh.png)")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    states = sorted(glob.glob(os.path.join(args.run_dir, "state_*.h5")))
    if not states:
        print(f"plot.py: no state_*.h5 in {args.run_dir}: run rubble hydro run examples/noh/noh.toml first",
              file=sys.stderr)
        return 2
    results = []
    for path in states:
        with h5py.File(path, "r") as f:
            t = float(f["Header"].attrs["Time"])
            r = np.linalg.norm(f["PartType0/Coordinates"][()], axis=1)
            rho = f["PartType0/Density"][()]
        if t <= 0:
            continue
        plateau, shock, inflow = measure(r, rho, t)
        results.append((t, r, rho, plateau, shock, inflow))
        print(f"t = {t:.3f} s: plateau {plateau:.2f} (exact {PLATEAU:.0f}, {100 * (plateau / PLATEAU - 1):+.1f} %), "
              f"shock at {shock:.3f} m (exact {t / 3:.3f} m, {100 * (shock / (t / 3) - 1):+.1f} %), "
              + (f"inflow density error {100 * inflow:.2f} %" if inflow is not None else "inflow not measured"))
    if not results:
        print(f"plot.py: {args.run_dir} holds only the initial state", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for t, r, rho, *_ in results:
            pts = ax.plot(r, rho, ".", ms=1.2, alpha=0.3, label=f"rubble, t = {t:.2f} s")
            re = np.linspace(1e-3, 1.0 - t, 400)
            exact = np.where(re < t / 3, PLATEAU, (1 + t / re) ** 2)
            ax.plot(re, exact, "-", color=pts[0].get_color(), lw=1.2, label=f"exact, t = {t:.2f} s")
        ax.set_xlim(0, 0.8)
        ax.set_ylim(0, 75)
        ax.set_xlabel("r [m]")
        ax.set_ylabel(r"$\rho$ [kg/m$^3$]")
        ax.set_title(r"Noh implosion, $\gamma = 5/3$, 20 particles per radius")
        ax.legend(fontsize=7)
        png = args.png or os.path.join(args.run_dir, "noh.png")
        fig.tight_layout()
        fig.savefig(png, dpi=130)
        print(f"wrote {png}")
    except ImportError:
        print("plot.py: matplotlib is not installed; no figure (apt-get install python3-matplotlib)")
    if args.check:
        t, _, _, plateau, shock, _ = results[-1]
        checks = [(t, "plateau", abs(plateau / PLATEAU - 1)), (t, "shock", abs(shock / (t / 3) - 1))]
        checks += [(ti, "inflow", e) for ti, *_, e in results if e is not None]
        if not any(k == "inflow" for _, k, _ in checks):
            print("FAIL: no output time leaves room to measure the inflow (an output before t = 0.4 s is needed)")
            return 1
        bad = [(ti, k, e) for ti, k, e in checks if not e <= BOUNDS[k]]
        for ti, k, e in bad:
            print(f"FAIL: t = {ti:.3f} s: the {k} error {100 * e:.2f} % exceeds {100 * BOUNDS[k]:.0f} %")
        if bad:
            return 1
        print(f"plateau, shock radius and inflow within their bounds {BOUNDS}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
