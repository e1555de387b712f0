#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The crater measure of workflows/porosity_cohesion_study.py on a made-up
crater whose volume and depth are known by construction.

A slab of a cubic lattice (spacing 0.5 m, so cells of 1 m hold 8 particles
each) loses a box of 2 x 2 x 2 cells open to its top face (the crater:
8 m^3, 2 m deep), a 1 m^3 cell deep inside (a void not joined to the
surface: not crater) and half of a cell beside the crater (kept: it holds
more than a quarter of its particles). Exact answer: 8 m^3 and 2 m."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "workflows"))
import porosity_cohesion_study as study  # noqa: E402

s = 0.5
g = (np.arange(20) + 0.5) * s - 5.0  # -4.75 .. 4.75: cells of 1 m from -4.75
x, y, z = np.meshgrid(g, g, g - 5.0, indexing="ij")  # z from -9.75 to -0.25, the top cell [-0.75, 0.25)
pos = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
n = len(pos)
first = {"Coordinates": pos, "Masses": np.full(n, 1000.0 * s ** 3), "Density": np.full(n, 1000.0),
         "BodyIDs": np.ones(n, dtype=np.int32)}


def inside(p, lo, hi):
    return np.all((p >= lo) & (p < hi), axis=1)


crater = inside(pos, [-0.75, -0.75, -1.75], [1.25, 1.25, 0.25])        # cells x, y 4-5, z the top two
void = inside(pos, [-3.75, -3.75, -6.75], [-2.75, -2.75, -5.75])       # one cell deep inside
half = inside(pos, [1.25, -0.75, -0.75], [2.25, 0.25, 0.25]) & (pos[:, 0] < 1.75)  # half of a cell
moved = pos.copy()
moved[crater | void | half] += [0.0, 0.0, 100.0]  # thrown far above the target
last = dict(first, Coordinates=moved)
volume, depth = study.crater(first, last)
rho = study.bulk_density(first)
ok = True
for name, got, want in (("volume (m^3)", volume, 8.0), ("depth (m)", depth, 2.0), ("bulk density", rho, 1000.0)):
    if abs(got - want) > 1e-9 * want:
        print(f"FAIL: crater {name} = {got}, expected {want} by construction")
        ok = False
    else:
        print(f"crater {name} = {got} (expected {want})")
sys.exit(0 if ok else 1)
