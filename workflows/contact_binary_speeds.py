#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The speed distribution of the contact-binary target after the subsurface
burst, at several resolutions, against ADRC n.d.'s 20-70 m/s.

For each target spacing: workflows/scenes/contact_binary/subsurface.toml
(80 kt in a cylinder 5 m below the surface, the inhomogeneous contact
binary of ADRC n.d.) run to --end-time with `rubble hydro run`; then the
target's mass-weighted distribution of speed about its centre of mass:
the mode of a histogram in log speed (10 bins per decade), the median, the
90th percentile, and the mass share between 20 and 70 m/s. ADRC n.d.
reports that "the resulting fragment distribution ... has a peak between
20-70 m/s, with a tail of high-speed ejecta" for its 2-D cylindrical run.

  contact_binary_speeds.py [--spacings 2.25,2,1.75] [--end-time 0.02]
      [--out DIR] [--rubble PATH] [--threads N] [--record CASE] [--check]
      [--plot FILE] [--median-change BOUND] [--mode-range LO,HI]

Writes DIR/speeds.csv (one row per spacing) and prints a table. Asserted
with --check: the median's relative change between the two finest
spacings below --median-change (the convergence), and the mode at the
finest spacing within --mode-range (set at the measured value, which the
paper's 20-70 m/s does not contain; docs/validation.md says why). --record
writes $RUBBLE_VALIDATION_RECORDS/CASE.json and CASE.png.
"""
import argparse
import glob
import os
import subprocess
import sys
import time

import h5py
import numpy as np

from validation_checks import Checks, plot_paths, save_figure, write_csv

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
SCENE = os.path.join(ROOT, "workflows", "scenes", "contact_binary", "subsurface.toml")
PAPER = (20.0, 70.0)  # m/s, ADRC n.d. section on the subsurface burst


def speeds(state):
    """The target's speeds about its centre of mass and their masses."""
    with h5py.File(state) as f:
        p = f["PartType0"]
        m, v = p["Masses"][:], p["Velocities"][:]
        for k in ("Coordinates", "Velocities", "Density", "InternalEnergy"):
            if not np.isfinite(p[k][:]).all():
                sys.exit(f"contact_binary_speeds.py: {state}: {k} is not finite")
    vc = v - (m[:, None] * v).sum(0) / m.sum()
    return np.linalg.norm(vc, axis=1), m


def summary(s, m):
    order = np.argsort(s)
    cum = np.cumsum(m[order]) / m.sum()
    edges = np.logspace(-1, 5, 61)
    hist, _ = np.histogram(s, bins=edges, weights=m)
    k = int(np.argmax(hist))
    band = ((s >= PAPER[0]) & (s <= PAPER[1]))
    return {"mode_m_s": float(np.sqrt(edges[k] * edges[k + 1])),
            "median_m_s": float(s[order][np.searchsorted(cum, 0.5)]),
            "p90_m_s": float(s[order][np.searchsorted(cum, 0.9)]),
            "share_20_70": float(m[band].sum() / m.sum())}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--spacings", default="2.25,2,1.75", help="target spacings in m (comma-separated, coarse first)")
    ap.add_argument("--end-time", type=float, default=0.02, help="simulated time, s")
    ap.add_argument("--out", default="contact_binary_speeds")
    ap.add_argument("--rubble", default=os.path.join(ROOT, "build", "bin", "rubble"))
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--median-change", type=float, help="asserted: the median's relative change between the two "
                                                            "finest spacings is below this")
    ap.add_argument("--mode-range", help="asserted: the mode at the finest spacing within LO,HI m/s")
    ap.add_argument("--record", help="validation case name: write $RUBBLE_VALIDATION_RECORDS/CASE.json")
    ap.add_argument("--check", action="store_true", help="exit 1 when an asserted comparison fails")
    ap.add_argument("--plot", help="write the cumulative speed distributions with the paper's band here")
    a = ap.parse_args()
    spacings = [float(x) for x in a.spacings.split(",")]
    os.makedirs(a.out, exist_ok=True)
    env = dict(os.environ)
    if a.threads:
        env["OMP_NUM_THREADS"] = str(a.threads)
    rows, dists = [], []
    for dx in spacings:
        d = os.path.join(a.out, f"dx{dx:g}")
        cmd = [a.rubble, "hydro", "run", SCENE, "--out", d, "--set", f"bodies.target.spacing={dx:g} m",
               "--set", f"run.end_time={a.end_time:g} s", "--set", f"output.every={a.end_time / 2:g} s"]
        start = time.time()
        with open(d + ".log", "w") as log:
            r = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)
        wall = time.time() - start
        if r.returncode != 0:
            sys.exit(f"contact_binary_speeds.py: {' '.join(cmd)} failed (exit {r.returncode}); see {d}.log")
        states = sorted(glob.glob(os.path.join(d, "state_*.h5")))
        s, m = speeds(states[-1])
        mid = summary(*speeds(states[-2]))
        row = {"spacing_m": dx, "particles": len(m), **summary(s, m), "median_half_time_m_s": mid["median_m_s"],
               "wall_s": round(wall, 1)}
        rows.append(row)
        dists.append((dx, s, m))
        print(f"spacing {dx:g} m: {len(m)} particles, mode {row['mode_m_s']:.1f}, median {row['median_m_s']:.1f} "
              f"(at half the time {mid['median_m_s']:.1f}), p90 {row['p90_m_s']:.1f} m/s, "
              f"{row['share_20_70']:.3f} of the mass at 20-70 m/s ({wall:.0f} s)", flush=True)
    write_csv(os.path.join(a.out, "speeds.csv"), rows)

    checks = Checks()
    check = checks.add

    paper = "ADRC n.d.: peak at 20-70 m/s (2-D)"
    for r in rows:
        check(f"mode of the speed distribution at {r['spacing_m']:g} m (m/s)", r["mode_m_s"], paper, "(reported)", None)
        check(f"mass share at 20-70 m/s at {r['spacing_m']:g} m", r["share_20_70"], paper, "(reported)", None)
        check(f"median speed at {r['spacing_m']:g} m (m/s)", r["median_m_s"], "", "(reported)", None)
    if len(rows) >= 2:
        change = abs(rows[-1]["median_m_s"] / rows[-2]["median_m_s"] - 1)
        bound = a.median_change
        check(f"median's change from {rows[-2]['spacing_m']:g} to {rows[-1]['spacing_m']:g} m", change,
              "converging:" if bound else "", f"< {bound:g}" if bound else "(reported)",
              None if bound is None else change < bound)
        p90 = abs(rows[-1]["p90_m_s"] / rows[-2]["p90_m_s"] - 1)
        check(f"90th percentile's change from {rows[-2]['spacing_m']:g} to {rows[-1]['spacing_m']:g} m", p90, "",
              "(reported)", None)
    if a.mode_range:
        lo, hi = (float(x) for x in a.mode_range.split(","))
        mode = rows[-1]["mode_m_s"]
        check(f"mode at the finest spacing, {rows[-1]['spacing_m']:g} m (m/s)", mode,
              "measured (the paper: 20-70):", f"{lo:g}-{hi:g}", lo <= mode <= hi)
    res = ", ".join(f"{r['spacing_m']:g} m ({r['particles']:,})" for r in rows) + f", to {a.end_time * 1e3:g} ms"
    records = checks.write(a.record, res)
    plots = plot_paths(a.plot, records, a.record)
    if plots:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.axvspan(*PAPER, color="0.85", label="ADRC n.d.: the peak, 20-70 m/s")
        for dx, s, m in dists:
            o = np.argsort(s)
            ax.semilogx(s[o], np.cumsum(m[o]) / m.sum(), label=f"rubble, {dx:g} m ({len(m):,} particles)")
        ax.set_xlim(1, 1e4)
        ax.set_xlabel("speed about the target's centre of mass (m/s)")
        ax.set_ylabel("cumulative mass share")
        ax.set_title(f"subsurface burst, 80 kt, at {a.end_time * 1e3:g} ms", fontsize=9)
        ax.legend(fontsize=7)
        save_figure(fig, plots)
    checks.finish(a.check)


if __name__ == "__main__":
    main()
