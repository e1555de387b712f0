#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Work-precision plot of the hydro accuracy study (rubble_hydro_accuracy CSV):
error against wall time, one panel per problem, colour by kernel, marker by
integrator, resolution along each line.

Usage: hydro_accuracy.py STUDY.csv OUT.png"""
import csv
import sys
from collections import defaultdict

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
problems = sorted({r["problem"] for r in rows})
fig, axes = plt.subplots(1, len(problems), figsize=(6 * len(problems), 4.5), squeeze=False)
colours = {"cubic_spline": "tab:blue", "wendland_c2": "tab:orange", "wendland_c4": "tab:green",
           "wendland_c6": "tab:red"}
markers = ["o", "s", "^", "v", "D", "x"]
labels = {"sod": "Sod: L1 density error, t = 0.2", "sedov": "Sedov: L1 density error (r < 1.5 R), t = 0.035",
          "wave": "elastic P wave: L2 error of v_x / A, t = 0.8 L/c_p",
          "noh": "Noh: post-shock density error against 64, t = 0.6",
          "cylinder": "spinning cylinder: rms sigma_r error, a quarter turn",
          "bar": "tensile bar: crack-onset time error"}
for ax, prob in zip(axes[0], problems):
    series = defaultdict(list)
    for r in rows:
        if r["problem"] != prob:
            continue
        integ = r["integrator"] + ("" if float(r["rtol"]) == 0 else f" rtol {float(r['rtol']):g}")
        if len({q.get("eta", "") for q in rows if q["problem"] == prob}) > 1:
            integ += f", eta {r['eta']}"  # a study over eta: one line each
        series[(r["kernel"], integ)].append((float(r["wall_s"]), float(r["error"]), int(r["resolution"])))
    integrators = sorted({k[1] for k in series})
    for (kernel, integ), pts in sorted(series.items()):
        pts.sort(key=lambda p: p[2])
        ax.plot([p[0] for p in pts], [max(p[1], 1e-6) for p in pts], marker=markers[integrators.index(integ) % 6],
                color=colours.get(kernel, "k"), label=f"{kernel}, {integ}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time [s] (2 cores)")
    ax.set_ylabel("error")
    ax.set_title(labels.get(prob, prob))
    ax.grid(True, which="both", alpha=0.3)
axes[0][-1].legend(fontsize=6, loc="best")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
print(f"wrote {sys.argv[2]}")
