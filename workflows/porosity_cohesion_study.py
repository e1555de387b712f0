#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The miluphcuda thesis's 32-run study (Rutz n.d., section 4) through the
campaign machinery: porosity 0, 17, 33, 50 % x cohesion 1 kPa .. 1 MPa x
impact angle 0 and 45 deg, each run the default campaign
(workflows/studies/porosity_cohesion_angle.toml), and its trends in beta and
in the crater.

  porosity_cohesion_study.py [--study FILE] [--out DIR] [--run] [--rubble PATH]
      [--record CASE] [--check] [--plot FILE]

--run runs the study first (`workflows/campaign.sh FILE --out DIR`; a rerun
redoes only what changed or did not finish); without it DIR/study.csv and
the runs' hydro states are read as they are. For each run: beta along the
impact direction and beta_n along the surface normal (the handoff's, from
the study's table) and the crater at the hydro stage's last state: the
target's lattice cut into cells of twice its spacing, a cell counted as
cavity when it was full at the start and keeps less than a quarter of its
particles, the crater being the cavity cells joined face to face to the
surface layer (so that a cell emptied inside by dilation does not count):
its volume and its depth below the surface.

Compared, and asserted with --check:
- in every series of four cohesions (at each porosity and angle) beta, and
  the crater volume, fall as the cohesion rises from 1 kPa to 1 MPa: the
  strength-regime scaling of Holsapple & Housen (2012), beta - 1 ~
  (rho U^2 / Y)^((3 mu - 1)/2) and V ~ (rho U^2 / Y)^(3 mu / 2) with mu > 1/3;
- at each cohesion and angle, beta falls from 0 to 50 % porosity
  (Holsapple & Housen 2012: porous targets couple less, mu about 0.4
  against 0.55);
- every beta below 2 (Rutz n.d. section 5: "upper limit beta below 2").
Reported, not asserted: the coupling exponent mu fitted to each head-on
series against Holsapple & Housen (2012)'s 0.4-0.55, and the 45 deg runs'
beta_n against the head-on beta. The thesis's own beta and crater values are
in its figures, not in its text, so they are not compared number by number
(docs/validation.md).

Writes DIR/study_trends.csv (one row per run) and prints a table; --record
writes $RUBBLE_VALIDATION_RECORDS/CASE.json and CASE.png.
"""
import argparse
import csv
import math
import os
import sys
import time
import tomllib

import h5py
import numpy as np

from validation_checks import Checks, plot_paths, save_figure, study_table, write_csv

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
STUDY = os.path.join(ROOT, "workflows", "studies", "porosity_cohesion_angle.toml")


def run_parameters(hydro):
    """A run's porosity, cohesion (Pa), impact angle (deg) and speed (m/s),
    from the scene its hydro stage resolved (SI units)."""
    path = os.path.join(hydro, "scene.resolved.toml")
    with open(path, "rb") as f:
        scene = tomllib.load(f)
    try:
        target, impact = scene["materials"]["target"], scene["bodies"]["impactor"]["impact"]
        return {"porosity": target["porosity"]["porosity"], "cohesion_pa": target["strength"]["cohesion"],
                "angle_deg": math.degrees(impact["angle"]), "speed_m_s": impact["speed"]}
    except KeyError as e:
        sys.exit(f"porosity_cohesion_study.py: {path}: no {e}; the study's scene needs a porous material 'target' "
                 "with a cohesion and a body 'impactor' with an impact")


def read_state(path):
    with h5py.File(path) as f:
        p = f["PartType0"]
        out = {k: p[k][:] for k in ("Coordinates", "Masses", "Density", "BodyIDs")}
    if not np.isfinite(out["Coordinates"]).all():
        sys.exit(f"porosity_cohesion_study.py: {path}: Coordinates are not finite")
    return out


def crater(first, last):
    """The crater at `last` against the target at `first` (module docstring):
    (volume in m^3, depth in m: the most cells of one column below its
    surface layer's top, times the cell size)."""
    target = np.bincount(first["BodyIDs"]).argmax()  # the body with the most particles
    t0 = first["BodyIDs"] == target
    x0 = first["Coordinates"][t0]
    spacing = float(np.median((first["Masses"][t0] / first["Density"][t0]) ** (1.0 / 3.0)))
    cell = 2.0 * spacing
    lo = x0.min(axis=0)
    shape = np.floor((x0.max(axis=0) - lo) / cell).astype(np.int64) + 1

    def count(x):  # target particles per cell of the first state's box
        k = np.floor((x - lo) / cell).astype(np.int64)
        k = k[((k >= 0) & (k < shape)).all(axis=1)]
        grid = np.zeros(tuple(shape), dtype=np.int64)
        np.add.at(grid, tuple(k.T), 1)
        return grid

    n0 = count(x0)
    full = n0 >= 0.5 * np.median(n0[n0 > 0])
    t1 = last["BodyIDs"] == target
    n1 = count(last["Coordinates"][t1])
    cavity = full & (n1 < 0.25 * n0)
    # The surface layer: the highest full cell of each column (the struck face is the top, +z).
    top = np.full(full.shape[:2], -1)
    for kz in range(full.shape[2]):
        top[full[:, :, kz]] = kz
    seen = np.zeros_like(cavity)
    stack = [(i, j, int(top[i, j])) for i, j in zip(*np.nonzero(top >= 0)) if cavity[i, j, top[i, j]]]
    for c in stack:
        seen[c] = True
    while stack:
        i, j, k = stack.pop()
        for d in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)):
            c = (i + d[0], j + d[1], k + d[2])
            if all(0 <= c[a] < cavity.shape[a] for a in range(3)) and cavity[c] and not seen[c]:
                seen[c] = True
                stack.append(c)
    i, j, k = np.nonzero(seen)
    depth = float((top[i, j] - k + 1).max() * cell) if k.size else 0.0  # in whole cells below the surface layer
    return float(seen.sum() * cell ** 3), depth


def bulk_density(state):
    """The mass-weighted density of the body with the most particles (the target)."""
    t = state["BodyIDs"] == np.bincount(state["BodyIDs"]).argmax()
    return float(np.average(state["Density"][t], weights=state["Masses"][t]))


def fit_mu(cohesions, betas, density, speed):
    """mu from beta - 1 ~ (rho U^2 / Y)^((3 mu - 1)/2) (Holsapple & Housen 2012)."""
    x = np.log(density * speed ** 2 / np.array(cohesions))
    y = np.log(np.array(betas) - 1.0)
    slope = np.polyfit(x, y, 1)[0]
    return (2.0 * slope + 1.0) / 3.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--study", default=STUDY)
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "porosity_cohesion_angle"))
    ap.add_argument("--run", action="store_true", help="run the study (workflows/campaign.sh) first")
    ap.add_argument("--rubble", default=os.path.join(ROOT, "build", "bin", "rubble"))
    ap.add_argument("--record", help="validation case name: write $RUBBLE_VALIDATION_RECORDS/CASE.json")
    ap.add_argument("--check", action="store_true", help="exit 1 when an asserted comparison fails")
    ap.add_argument("--plot", help="write beta and the crater volume against cohesion here")
    ap.add_argument("--cohesion-effect", type=float, default=1.22,
                    help="asserted: (beta - 1) at 1 kPa over that at 1 MPa lies between 1 and this in every series")
    a = ap.parse_args()
    start = time.time()
    table = study_table("porosity_cohesion_study.py", a.study, a.out, a.rubble, a.run)
    rows = []
    for r in csv.DictReader(open(table)):
        for k in ("beta", "beta_normal"):
            if k not in r:
                sys.exit(f"porosity_cohesion_study.py: {table}: no column '{k}'; is {a.study} a campaign study?")
        hydro = os.path.join(a.out, "runs", r["run"], "hydro")
        last = open(os.path.join(hydro, "last_state.txt")).read().strip()
        last = last if os.path.isabs(last) else os.path.join(hydro, last)
        first = read_state(os.path.join(hydro, "state_0000.h5"))
        volume, depth = crater(first, read_state(last))
        rows.append({"run": r["run"], **run_parameters(hydro), "beta": float(r["beta"]),
                     "beta_normal": float(r["beta_normal"]), "crater_volume_m3": volume, "crater_depth_m": depth,
                     "target_density": bulk_density(first)})
    if len(rows) != 32:
        sys.exit(f"porosity_cohesion_study.py: {table} has {len(rows)} runs, not the study's 32")
    write_csv(os.path.join(a.out, "study_trends.csv"), rows)
    print(f"{'porosity':>8} {'Y (Pa)':>9} {'angle':>5} {'beta':>7} {'beta_n':>7} {'crater m^3':>10} {'depth m':>7}")
    for r in rows:
        print(f"{r['porosity']:8.2f} {r['cohesion_pa']:9.3g} {r['angle_deg']:5.0f} {r['beta']:7.3f} {r['beta_normal']:7.3f} "
              f"{r['crater_volume_m3']:10.2f} {r['crater_depth_m']:7.2f}")

    checks = Checks()
    check = checks.add
    porosities = sorted({r["porosity"] for r in rows})
    cohesions = sorted({r["cohesion_pa"] for r in rows})
    angles = sorted({r["angle_deg"] for r in rows})

    def series(phi, angle):
        return sorted((r for r in rows if r["porosity"] == phi and r["angle_deg"] == angle),
                      key=lambda r: r["cohesion_pa"])

    hh = "Holsapple & Housen 2012: beta - 1 ~ (rho U^2/Y)^((3 mu - 1)/2), a factor 2.0-9.4 over the 1000-fold Y"
    for angle in angles:
        for phi in porosities:
            s = series(phi, angle)
            b = [r["beta"] for r in s]
            v = [r["crater_volume_m3"] for r in s]
            where = f"porosity {phi:g}, {angle:g} deg"
            ratio = (b[0] - 1.0) / (b[-1] - 1.0)
            check(f"beta - 1, 1 kPa over 1 MPa, {where}", ratio, f"{hh}; measured:",
                  f"1-{a.cohesion_effect:g}", 1.0 < ratio < a.cohesion_effect)
            check(f"crater volume, 1 kPa over 1 MPa, {where}", v[0] / v[-1] if v[-1] > 0 else float("nan"),
                  "Holsapple & Housen 2012: V ~ (rho U^2/Y)^(3 mu/2)", "(reported)", None)
    for angle in angles:
        for y in cohesions:
            by = {r["porosity"]: r for r in rows if r["cohesion_pa"] == y and r["angle_deg"] == angle}
            ratio = by[porosities[0]]["beta"] / by[porosities[-1]]["beta"]
            check(f"beta at porosity {porosities[0]:g} over {porosities[-1]:g}, {y:g} Pa, {angle:g} deg", ratio,
                  "Holsapple & Housen 2012: porous targets couple less", "> 1", ratio > 1)
            if y == cohesions[0]:
                v0, v1 = by[porosities[0]]["crater_volume_m3"], by[porosities[-1]]["crater_volume_m3"]
                check(f"crater volume at porosity {porosities[-1]:g} over {porosities[0]:g}, {y:g} Pa, {angle:g} deg",
                      v1 / v0 if v0 > 0 else float("nan"), "", "(reported)", None)
    top = max(r["beta"] for r in rows)
    check("largest beta of the 32 runs", top, "Rutz n.d. section 5: upper limit below 2", "< 2", top < 2)
    for phi in porosities:
        s = series(phi, angles[0])
        if all(r["beta"] > 1 for r in s):
            mu = fit_mu([r["cohesion_pa"] for r in s], [r["beta"] for r in s], s[0]["target_density"],
                        s[0]["speed_m_s"])
            check(f"coupling exponent mu fitted to beta, porosity {phi:g}, head-on", mu,
                  "Holsapple & Housen 2012: about 0.4 (porous) to 0.55 (non-porous)", "(reported)", None)
    if len(angles) > 1:
        for phi in porosities:
            for y in cohesions:
                b0 = next(r["beta"] for r in rows if r["porosity"] == phi and r["cohesion_pa"] == y
                          and r["angle_deg"] == angles[0])
                bn = next(r["beta_normal"] for r in rows if r["porosity"] == phi and r["cohesion_pa"] == y
                          and r["angle_deg"] == angles[-1])
                check(f"beta_n at {angles[-1]:g} deg over head-on beta, porosity {phi:g}, {y:g} Pa", bn / b0, "",
                      "(reported)", None)

    records = checks.write(a.record, "the default campaign's demo resolution (0.5 m spacing, 10 m half-sphere), "
                           f"32 runs, {time.time() - start:.0f} s")
    plots = plot_paths(a.plot, records, a.record)
    if plots:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        for phi in porosities:
            for angle, style in zip(angles, ("-o", "--s")):
                s = series(phi, angle)
                y = [r["cohesion_pa"] for r in s]
                key = "beta" if angle == angles[0] else "beta_normal"
                axes[0].semilogx(y, [r[key] for r in s], style, label=f"{phi:.0%} porous, {angle:g} deg")
                axes[1].loglog(y, [max(r["crater_volume_m3"], 1e-3) for r in s], style,
                               label=f"{phi:.0%} porous, {angle:g} deg")
        axes[0].axhline(2.0, color="0.6", lw=0.8)
        axes[0].set_ylabel("beta (head-on) / beta_n (45 deg)")
        axes[1].set_ylabel("crater volume at the last state (m^3)")
        for ax in axes:
            ax.set_xlabel("target cohesion (Pa)")
            ax.legend(fontsize=6)
        save_figure(fig, plots)
    checks.finish(a.check)


if __name__ == "__main__":
    main()
