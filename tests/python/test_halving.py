#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""workflows/plots/halving.py on studies whose answer is known in closed form.

Reference: a 3-D second-order scheme, error = 0.5 res^-2 and wall = 1e-4
res^4 (particles ~ res^3, steps ~ res), has error ~ wall^-1/2, so halving
the error costs 2^2 = 4 times the wall time, and its order is 2; a series
whose error grows with time is reported as not falling."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "workflows", "plots"))
import halving  # noqa: E402

rows = []
for res in (16, 32, 64):
    rows.append({"problem": "blast", "kernel": "k", "resolution": str(res), "wall_s": str(1e-4 * res ** 4),
                 "error": str(0.5 * res ** -2.0)})
    rows.append({"problem": "stall", "kernel": "k", "resolution": str(res), "wall_s": str(1e-4 * res ** 4),
                 "error": str(0.1 * res ** 0.5)})
lines = halving.halving_table(rows, ["problem", "kernel"], "resolution", "wall_s", "error", order=True)
print("\n".join(lines))
ok = True
blast = [l for l in lines if l.startswith("| blast")]
stall = [l for l in lines if l.startswith("| stall")]
if len(blast) != 1 or "| 2.00 |" not in blast[0] or "| 4 times the wall time |" not in blast[0]:
    print(f"FAIL: the second-order series should read order 2.00 and 4 times the wall time: {blast}")
    ok = False
if len(stall) != 1 or "does not fall measurably" not in stall[0]:
    print(f"FAIL: the series whose error grows should say it does not fall: {stall}")
    ok = False
slope = halving.slope([(1.0, 1.0), (10.0, 0.1)])
if abs(slope + 1.0) > 1e-12:
    print(f"FAIL: slope of y = 1/x is {slope}, expected -1")
    ok = False
sys.exit(0 if ok else 1)
