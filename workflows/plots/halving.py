#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""What halving an error costs, from an accuracy study's CSV rows.

A series is the rows that share every knob but the one that buys accuracy
(resolution, opening angle, tolerance). Along a series the error is fitted
as a power of the wall time, error ~ wall^s (least squares on the logs), so
that halving the error costs 2^(-1/s) times the wall time; where the study
varies a resolution, the fitted order p (error ~ resolution^-p) is given
too. A series whose error does not fall as the time grows (a fitted slope
above -0.1, more than 2^10 times the time per halving) says so.

  halving.py STUDY.csv SERIES_KEYS VARY WALL ERROR   (a Markdown table on stdout)
e.g. halving.py hydro.csv problem,kernel,integrator,rtol,courant,eta resolution wall_s error
"""
import csv
import math
import sys
from collections import defaultdict


def slope(points):
    """Least-squares slope of log y over log x for the (x, y) with both positive and finite."""
    pts = [(math.log(x), math.log(y)) for x, y in points if x > 0 and y > 0 and math.isfinite(x) and math.isfinite(y)]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx


def halving_table(rows, series, vary, wall, error, order=False):
    """Markdown lines: one row per series with at least two points."""
    groups = defaultdict(list)
    for r in rows:
        groups[tuple(r[k] for k in series)].append(r)
    head = list(series) + [vary + " (from-to)", "error (from-to)", "wall s (from-to)"]
    head += (["fitted order"] if order else []) + ["to halve the error"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for key, rs in sorted(groups.items()):
        if len(rs) < 2:
            continue
        rs = sorted(rs, key=lambda r: float(r[wall]))
        pts = [(float(r[wall]), float(r[error])) for r in rs]
        s = slope(pts)
        if s is None:
            continue
        # (a slope above -0.1 means more than 2^10 times the time: no trend these points can show)
        if s < -0.1:
            cost = f"{2 ** (-1 / s):.3g} times the wall time"
        else:
            cost = f"does not fall measurably here (error x{pts[-1][1] / pts[0][1]:.3g} for x{pts[-1][0] / pts[0][0]:.3g} time)"
        cells = list(key) + [f"{rs[0][vary]}-{rs[-1][vary]}", f"{pts[0][1]:.3g}-{pts[-1][1]:.3g}",
                             f"{pts[0][0]:.3g}-{pts[-1][0]:.3g}"]
        if order:
            p = slope([(float(r[vary]), float(r[error])) for r in rs])
            cells.append("" if p is None else f"{-p:.2f}")
        lines.append("| " + " | ".join(cells + [cost]) + " |")
    return lines


def main(argv):
    if len(argv) != 6:
        sys.stderr.write(__doc__)
        return 2
    rows = list(csv.DictReader(open(argv[1])))
    for c in argv[2].split(",") + [argv[3], argv[4], argv[5]]:
        if rows and c not in rows[0]:
            sys.stderr.write(f"halving.py: {argv[1]} has no column '{c}' (it has {', '.join(rows[0])})\n")
            return 2
    print("\n".join(halving_table(rows, argv[2].split(","), argv[3], argv[4], argv[5], order=argv[3] == "resolution")))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
