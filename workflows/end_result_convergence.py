#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""What the hydro resolution and the N-body opening angle do to the end
result: the default campaign over target spacing x theta
(workflows/studies/accuracy_end_result.toml) through the campaign
machinery, and whether its answers converge.

  end_result_convergence.py [--study FILE] [--out DIR] [--run] [--rubble PATH]
      [--model patched-conics] [--bound QUANTITY=FINEST,THETA ...] [--record CASE]
      [--check] [--plot FILE]

--run runs the study first (`workflows/campaign.sh FILE --out DIR`; a rerun
redoes only what changed or did not finish); otherwise DIR/study.csv is
read as it is. For one orbit model (--model), the quantities an analyst
takes away: the impacting mass fraction (at the campaign's middle lead
time), beta, the largest remnant before and after reaccumulation. For each
quantity:
- along the spacing at the smallest theta: the change between the two
  finest spacings against the change between the two coarsest (falling
  when the answer converges), and the finest one's change;
- along theta at the finest spacing: the change between the two smallest
  opening angles.
A change is relative to the finer (or the smaller-theta) value, or
absolute where that value is below 1e-3 (an impacting fraction near zero).
--bound QUANTITY=FINEST,THETA asserts that quantity's finest change below
FINEST and its theta change below THETA (bounds set from the measurement;
either may be left empty); --check exits 1 when one is exceeded. Writes DIR/convergence.csv; --record
writes $RUBBLE_VALIDATION_RECORDS/CASE.json and CASE.png.
"""
import argparse
import csv
import os
import sys
import time
import tomllib

from validation_checks import Checks, plot_paths, save_figure, study_table, write_csv

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
STUDY = os.path.join(ROOT, "workflows", "studies", "accuracy_end_result.toml")
SPACING, THETA, MODEL = "bodies.target.spacing", "nbody:gravity.theta", "campaign:orbits.model"
QUANTITIES = {"impacting_mass_fraction": "impacting mass fraction", "beta": "beta",
              "largest_remnant_fraction": "largest remnant (handoff)",
              "reaccumulated_largest_fraction": "largest remnant (after reaccumulation)"}


def change(fine, coarse):
    """Relative to the finer value, absolute where it is below 1e-3."""
    return abs(fine - coarse) / (abs(fine) if abs(fine) >= 1e-3 else 1.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--study", default=STUDY)
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "accuracy_end_result"))
    ap.add_argument("--run", action="store_true", help="run the study (workflows/campaign.sh) first")
    ap.add_argument("--rubble", default=os.path.join(ROOT, "build", "bin", "rubble"))
    ap.add_argument("--model", default="patched-conics", help="the orbit model whose runs are compared")
    ap.add_argument("--bound", action="append", default=[],
                    help="QUANTITY=FINEST,THETA: asserted bounds on its finest and theta changes")
    ap.add_argument("--record", help="validation case name: write $RUBBLE_VALIDATION_RECORDS/CASE.json")
    ap.add_argument("--check", action="store_true", help="exit 1 when an asserted comparison fails")
    ap.add_argument("--plot", help="write each quantity against the spacing, one line per theta, here")
    a = ap.parse_args()
    start = time.time()
    table = study_table("end_result_convergence.py", a.study, a.out, a.rubble, a.run)
    bounds = {}
    for text in a.bound:
        q, _, values = text.partition("=")
        parts = values.split(",")
        if q not in QUANTITIES or len(parts) != 2:
            sys.exit(f"end_result_convergence.py: --bound {text}: give QUANTITY=FINEST,THETA with QUANTITY one of "
                     f"{', '.join(QUANTITIES)} (a bound may be empty)")
        try:
            bounds[q] = {k: float(v) for k, v in zip(("finest_change", "theta_change"), parts) if v}
        except ValueError:
            sys.exit(f"end_result_convergence.py: --bound {text}: the bounds must be numbers")
    rows = []
    for r in csv.DictReader(open(table)):
        for k in (SPACING, THETA):
            if k not in r:
                sys.exit(f"end_result_convergence.py: {table}: no column '{k}'; the study must vary {SPACING} and {THETA}")
        if r.get(MODEL, a.model) != a.model:
            continue
        with open(os.path.join(a.out, "runs", r["run"], "hydro", "scene.resolved.toml"), "rb") as f:
            spacing = tomllib.load(f)["bodies"]["target"]["spacing"]  # in m, as the hydro stage resolved it
        rows.append({"run": r["run"], "spacing_m": spacing, "theta": float(r[THETA]),
                     **{q: float(r[q]) for q in QUANTITIES}})
    spacings = sorted({r["spacing_m"] for r in rows}, reverse=True)   # coarse first
    thetas = sorted({r["theta"] for r in rows}, reverse=True)         # loose first
    if len(spacings) < 3 or len(thetas) < 2:
        sys.exit(f"end_result_convergence.py: {table}: {len(spacings)} spacings and {len(thetas)} opening angles for "
                 f"model {a.model}; the comparison needs at least 3 and 2")
    at = {(r["spacing_m"], r["theta"]): r for r in rows}
    for s in spacings:
        for t in thetas:
            if (s, t) not in at:
                sys.exit(f"end_result_convergence.py: {table}: no run at spacing {s:g} m and theta {t:g}")
    out = []
    for q in QUANTITIES:
        line = [at[(s, thetas[-1])][q] for s in spacings]
        out.append({"quantity": q, **{f"spacing_{s:g}_m": v for s, v in zip(spacings, line)},
                    **{f"theta_{t:g}": at[(spacings[-1], t)][q] for t in thetas}})
    write_csv(os.path.join(a.out, "convergence.csv"), out)
    print(f"{'quantity':40}" + "".join(f"{f'{s:g} m':>12}" for s in spacings)
          + "".join(f"{f'theta {t:g}':>12}" for t in thetas))
    for r in out:
        print(f"{QUANTITIES[r['quantity']]:40}" + "".join(f"{r[f'spacing_{s:g}_m']:12.5g}" for s in spacings)
              + "".join(f"{r[f'theta_{t:g}']:12.5g}" for t in thetas))

    checks = Checks()
    check = checks.add
    for q, name in QUANTITIES.items():
        v = [at[(s, thetas[-1])][q] for s in spacings]
        coarse, fine = change(v[1], v[0]), change(v[-1], v[-2])
        check(f"{name}: change {spacings[0]:g} to {spacings[1]:g} m (theta {thetas[-1]:g})", coarse, "", "(reported)",
              None)
        check(f"{name}: change {spacings[-2]:g} to {spacings[-1]:g} m over the coarser pair's", fine / coarse
              if coarse > 0 else float("nan"), "converging: below 1", "(reported)", None)
        b = bounds.get(q, {})
        lim = b.get("finest_change")
        check(f"{name}: change {spacings[-2]:g} to {spacings[-1]:g} m (theta {thetas[-1]:g})", fine,
              "measured:" if lim is not None else "", f"< {lim:g}" if lim is not None else "(reported)",
              None if lim is None else fine < lim)
        tv = [at[(spacings[-1], t)][q] for t in thetas]
        tc = change(tv[-1], tv[-2])
        lim = b.get("theta_change")
        check(f"{name}: change theta {thetas[-2]:g} to {thetas[-1]:g} at {spacings[-1]:g} m", tc,
              "measured:" if lim is not None else "", f"< {lim:g}" if lim is not None else "(reported)",
              None if lim is None else tc < lim)
    res = (f"target spacings {', '.join(f'{s:g}' for s in spacings)} m x theta {', '.join(f'{t:g}' for t in thetas)}, "
           f"{a.model}, {time.time() - start:.0f} s")
    records = checks.write(a.record, res)
    plots = plot_paths(a.plot, records, a.record)
    if plots:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, len(QUANTITIES), figsize=(4 * len(QUANTITIES), 3.6))
        for ax, (q, name) in zip(axes, QUANTITIES.items()):
            for t in thetas:
                ax.plot(spacings, [at[(s, t)][q] for s in spacings], "-o", label=f"theta {t:g}")
            ax.invert_xaxis()
            ax.set_xlabel("target spacing (m), finer to the right")
            ax.set_title(name, fontsize=9)
            ax.legend(fontsize=7)
        save_figure(fig, plots)
    checks.finish(a.check)


if __name__ == "__main__":
    main()
