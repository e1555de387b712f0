#!/usr/bin/env /usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The price of the Courant constant: error and wall time against C.

Left: each verification problem's error (rubble_hydro_accuracy --courant)
relative to its value at the default C = 0.3. Middle: the energy change of
those runs and of the hard impacts (the four cases of
StrengthHardCase.HypervelocityImpactsIntoPorousFracturingRockStayStable, run
by the commands in docs/performance.md), with the 1 % bound the hard-case
test asserts. Right: wall time against C.

Usage: hydro_courant.py STUDY.csv HARD.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

study, hard, png = sys.argv[1:4]
rows = [r for r in csv.DictReader(open(study)) if r["error"] != "inf"]
fig, axes = plt.subplots(1, 3, figsize=(11.5, 3.5))
for key in sorted({(r["problem"], r["resolution"]) for r in rows}):
    sel = sorted((float(r["courant"]), float(r["error"]), abs(float(r["energy_change"])), float(r["wall_s"]))
                 for r in rows if (r["problem"], r["resolution"]) == key)
    ref = [e for c, e, _, _ in sel if abs(c - 0.3) < 1e-9]
    if not ref:
        continue
    label = f"{key[0]} {key[1]}"
    axes[0].plot([s[0] for s in sel], [s[1] / ref[0] for s in sel], "o-", ms=3, label=label)
    axes[1].plot([s[0] for s in sel], [s[2] for s in sel], "o-", ms=3, label=label)
    axes[2].plot([s[0] for s in sel], [s[3] for s in sel], "o-", ms=3, label=label)
hrows = list(csv.DictReader(open(hard)))
for case in sorted({r["case"] for r in hrows}):
    sel = sorted((float(r["courant"]), abs(float(r["energy_change"]))) for r in hrows if r["case"] == case)
    axes[1].plot([c for c, _ in sel], [e for _, e in sel], "s--", ms=2.5, lw=0.8, label=f"hard: {case}")
axes[0].axvline(0.3, color="grey", lw=0.5)
axes[0].set_ylim(0.6, 1.3)
axes[0].set_xlabel("Courant constant C")
axes[0].set_ylabel("error / error at C = 0.3")
axes[0].set_title("errors (the wave 120 beyond 0.7: unstable)", fontsize=8)
axes[0].legend(fontsize=6)
axes[1].axhline(1e-2, color="red", lw=0.7, ls=":", label="hard-case bound")
axes[1].set_xlabel("Courant constant C")
axes[1].set_ylabel("|energy change| over the run")
axes[1].set_yscale("log")
axes[1].set_ylim(1e-6, 1e-1)
axes[1].legend(fontsize=5, ncol=2)
axes[2].set_xlabel("Courant constant C")
axes[2].set_ylabel("wall time [s] (2 threads)")
axes[2].set_yscale("log")
fig.suptitle("rubble hydro: the Courant constant (leapfrog, Wendland C2)", fontsize=9)
fig.tight_layout()
fig.savefig(png, dpi=130)
print(f"wrote {png}")
