#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Work-precision plot of the N-body accuracy study (rubble_nbody_accuracy CSV):
left, median force error against wall time (colour by multipole order, theta
along each line); right, energy error after two crossing times against wall
time (colour by time step, marker by method and order).

Usage: nbody_accuracy.py STUDY.csv OUT.png"""
import csv
import sys
from collections import defaultdict

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))

# force error: one line per (order, steps) through theta
series = defaultdict(list)
for r in rows:
    if r["method"] != "tree":
        continue
    series[(int(r["order"]), int(r["steps_per_crossing"]))].append(
        (float(r["wall_s"]), float(r["median_force_error"]), float(r["theta"])))
colours = {0: "tab:blue", 2: "tab:red"}
for (order, per), pts in sorted(series.items()):
    if per != 50:
        continue
    pts.sort()
    ax1.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=colours[order],
             label=("quadrupole" if order == 2 else "monopole") + ", dt = t_cr/50")
    for w, e, th in pts:
        ax1.annotate(f"θ={th:g}", (w, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
ax1.set_xscale("log")
ax1.set_yscale("log")
ax1.set_xlabel("wall time of the run [s]")
ax1.set_ylabel("median relative force error")
ax1.set_title("Plummer N = 4000: tree force error")
ax1.legend(fontsize=8)

markers = {("direct", 2): "*", ("tree", 0): "o", ("tree", 2): "s"}
step_colours = {25: "tab:green", 50: "tab:orange", 100: "tab:purple"}
for r in rows:
    key = (r["method"], int(r["order"]))
    per = int(r["steps_per_crossing"])
    ax2.plot(float(r["wall_s"]), float(r["energy_error"]), markers[key], color=step_colours[per], ms=6)
for per, c in step_colours.items():
    ax2.plot([], [], "o", color=c, label=f"dt = t_cr/{per}")
for (m, o), mk in markers.items():
    ax2.plot([], [], mk, color="gray", label=m if m == "direct" else f"tree, {'quadrupole' if o == 2 else 'monopole'}")
ax2.set_xscale("log")
ax2.set_yscale("log")
ax2.set_xlabel("wall time of the run [s]")
ax2.set_ylabel("|ΔE/E| after 2 crossing times")
ax2.set_title("energy error: time step against tree accuracy")
ax2.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
print("wrote", sys.argv[2])
