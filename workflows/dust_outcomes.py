#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Collision outcomes of equal porous SiO2 dust aggregates (stick, bounce,
fragment) over filling factor and speed, against Geretshauser et al. (2013).

Two equal spheres of the filling-factor model (workflows/scenes/
dust_aggregates.toml with the projectile's radius set to the target's),
head-on, for each filling factor and speed: `rubble hydro run`, then
`rubble handoff --no-damage` on the last two outputs, whose collision
outcome (docs/handoff.md "Collision outcome": the four-population model of
Geretshauser et al. 2011) is the run's. A run whose outcome differs between
its last two outputs has not settled and is reported as such.

Compared with Geretshauser et al. (2013)'s Fig. 4 (10 cm aggregates at 0.1,
0.3, 0.5 and 1 m/s): filling factor 0.15 sticks at every speed, 0.35 and
0.55 bounce at every speed (0.55 with some fragmentation at 1 m/s).

  dust_outcomes.py [--phis 0.15,0.35,0.55] [--speeds 0.1,0.3,0.5,1]
      [--radius 0.1] [--spacing 0.01] [--end-time 0.3] [--jobs 2]
      [--out DIR] [--rubble PATH] [--expect LIST] [--record CASE] [--check]
      [--plot FILE]

Writes DIR/outcomes.csv (one row per run: both outputs' outcomes, the four
populations, the two largest fragments' filling factors and separation
speed, and the two bodies' separation speed at both outputs: a stick whose
bodies still recede is a rebound held by a neck of material) and prints a
table. --expect gives the outcomes the
runs are asserted to give (row-major over phis x speeds, comma-separated:
the measured ones where they differ from the paper's, so that a change
shows); --check exits 1 when a run differs from it or has not settled.
--record writes $RUBBLE_VALIDATION_RECORDS/CASE.json and CASE.png for
docs/validation.md (workflows/validate.sh).
"""
import argparse
import concurrent.futures
import os
import subprocess
import sys
import time

import h5py

from validation_checks import Checks, plot_paths, save_figure, write_csv

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
SCENE = os.path.join(ROOT, "workflows", "scenes", "dust_aggregates.toml")


# Geretshauser et al. (2013), Fig. 4: the outcome at every speed of 0.1-1 m/s.
PUBLISHED = {0.15: "stick", 0.35: "bounce", 0.55: "bounce"}


def published(phi):
    """The paper's outcome at this filling factor, or None where it ran none."""
    return next((o for p, o in PUBLISHED.items() if abs(p - phi) < 1e-9), None)


def outcome(rubble, state, out):
    """`rubble handoff` on a state: its /CollisionOutcome attributes."""
    r = subprocess.run([rubble, "handoff", state, "--no-damage", "--out", out], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"dust_outcomes.py: rubble handoff {state} failed:\n{r.stdout}{r.stderr}")
    with h5py.File(out) as f:
        a = dict(f["CollisionOutcome"].attrs)
    return {k: (v.decode() if isinstance(v, bytes) else v.item() if hasattr(v, "item") else v) for k, v in a.items()}


def run_one(a, phi, speed):
    tag = f"phi{phi:g}_v{speed:g}"
    d = os.path.join(a.out, tag)
    cmd = [a.rubble, "hydro", "run", SCENE, "--out", d,
           "--set", f"materials.dust.porosity.filling_factor={phi:g}",
           "--set", f"bodies.target.radius={a.radius:g} m", "--set", f"bodies.projectile.radius={a.radius:g} m",
           "--set", f"bodies.target.spacing={a.spacing:g} m", "--set", f"bodies.projectile.spacing={a.spacing:g} m",
           "--set", f"bodies.projectile.impact.speed={speed:g} m/s",
           "--set", f"run.end_time={a.end_time:g} s", "--set", f"output.every={a.end_time / 3:g} s"]
    env = dict(os.environ, OMP_NUM_THREADS=str(a.threads))
    start = time.time()
    with open(d + ".log", "w") as log:
        r = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)
    wall = time.time() - start
    if r.returncode != 0:
        sys.exit(f"dust_outcomes.py: {' '.join(cmd)} failed (exit {r.returncode}); see {d}.log")
    states = sorted(f for f in os.listdir(d) if f.startswith("state_") and f.endswith(".h5"))
    before = outcome(a.rubble, os.path.join(d, states[-2]), os.path.join(d, "fragments_before.h5"))
    end = outcome(a.rubble, os.path.join(d, states[-1]), os.path.join(d, "fragments_end.h5"))
    with h5py.File(os.path.join(d, states[-1])) as f:
        particles = f["PartType0"]["Masses"].shape[0]
    mass = end["TargetMass"] + end["ProjectileMass"]
    return {"phi": phi, "speed_m_s": speed, "outcome": end["Outcome"], "outcome_before": before["Outcome"],
            "settled": end["Outcome"] == before["Outcome"], "published": published(phi),
            "largest": end["LargestMass"] / mass, "second": end["SecondLargestMass"] / mass,
            "power_law": end["PowerLawMass"] / mass, "sub_resolution": end["SubResolutionMass"] / mass,
            "phi_largest": end["LargestFillingFactor"], "phi_second": end["SecondLargestFillingFactor"],
            "separation_speed_m_s": end["SeparationSpeed"],
            "bodies_separation_m_s": end.get("BodiesSeparationSpeed", float("nan")),
            "bodies_separation_before_m_s": before.get("BodiesSeparationSpeed", float("nan")),
            "particles": particles, "wall_s": round(wall, 1)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--phis", default="0.15,0.35,0.55", help="filling factors (comma-separated)")
    ap.add_argument("--speeds", default="0.1,0.3,0.5,1", help="collision speeds in m/s (comma-separated)")
    ap.add_argument("--radius", type=float, default=0.1, help="radius of each aggregate, m")
    ap.add_argument("--spacing", type=float, default=0.01, help="particle spacing, m")
    ap.add_argument("--end-time", type=float, default=0.3, help="simulated time of each run, s")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time")
    ap.add_argument("--threads", type=int, default=1, help="OpenMP threads per run")
    ap.add_argument("--out", default="dust_outcomes")
    ap.add_argument("--rubble", default=os.path.join(ROOT, "build", "bin", "rubble"))
    ap.add_argument("--expect", help="asserted outcomes, row-major over phis x speeds (comma-separated)")
    ap.add_argument("--record", help="validation case name: write $RUBBLE_VALIDATION_RECORDS/CASE.json")
    ap.add_argument("--check", action="store_true", help="exit 1 when a run differs from --expect or has not settled")
    ap.add_argument("--plot", help="write the outcome map with the published outcomes here")
    a = ap.parse_args()
    phis = [float(x) for x in a.phis.split(",")]
    speeds = [float(x) for x in a.speeds.split(",")]
    cells = [(p, v) for p in phis for v in speeds]
    expect = a.expect.split(",") if a.expect else None
    if expect is not None and len(expect) != len(cells):
        sys.exit(f"dust_outcomes.py: --expect has {len(expect)} outcomes for {len(cells)} runs "
                 f"({len(phis)} filling factors x {len(speeds)} speeds)")
    os.makedirs(a.out, exist_ok=True)
    start = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        rows = list(pool.map(lambda c: run_one(a, *c), cells))
    wall = time.time() - start
    write_csv(os.path.join(a.out, "outcomes.csv"), rows)
    print(f"{'phi':>5} {'v (m/s)':>8} {'outcome':>14} {'before':>14} {'published':>10} {'largest':>8} "
          f"{'second':>7} {'debris':>7} {'phi_1':>6} {'v_bodies':>9} {'before':>8} {'wall_s':>7}")
    for r in rows:
        print(f"{r['phi']:5g} {r['speed_m_s']:8g} {r['outcome']:>14} {r['outcome_before']:>14} {r['published'] or '-':>10} "
              f"{r['largest']:8.4f} {r['second']:7.4f} {r['power_law'] + r['sub_resolution']:7.4f} "
              f"{r['phi_largest']:6.3f} {r['bodies_separation_m_s']:+9.4f} {r['bodies_separation_before_m_s']:+8.4f} "
              f"{r['wall_s']:7.0f}")
    compared = [r for r in rows if r["published"]]
    agree = sum(r["outcome"] == r["published"] for r in compared)
    print(f"{agree} of {len(compared)} runs with a published outcome give it; {len(rows)} runs in {wall:.0f} s")

    checks = Checks()
    for k, r in enumerate(rows):
        cell = f"phi = {r['phi']:g}, {r['speed_m_s']:g} m/s"
        want = expect[k] if expect else None
        ok = None if want is None else (r["outcome"] == want and r["settled"])
        paper = r["published"] or "none at this filling factor"
        if want is None:
            reference, bound = f"Geretshauser et al. 2013 Fig. 4: {paper}", "(reported)"
        elif want == r["published"]:
            reference, bound = "Geretshauser et al. 2013 Fig. 4:", want
        else:
            reference, bound = "measured (the paper:", f"{paper}): {want}"
        checks.add(f"outcome at {cell}", r["outcome"], reference, bound, ok,
                   message=f"{cell}: {r['outcome']} at the end, {r['outcome_before']} at the output before, "
                           f"asserted {want} (settled at both)")
    checks.add("runs giving the published outcome", agree, "of", str(len(compared)), None)
    res = f"{a.radius / a.spacing:g} particles per radius ({rows[0]['particles']:,} particles), to {a.end_time:g} s"
    records = checks.write(a.record, res)
    plots = plot_paths(a.plot, records, a.record)
    if plots:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        style = {"stick": ("o", "C2"), "bounce": ("s", "C0"), "fragment": ("X", "C3"),
                 "mass transfer": ("D", "C1"), "approaching": ("v", "0.5")}
        fig, ax = plt.subplots(figsize=(6, 3.8))
        seen = set()
        for r in rows:
            m, c = style[r["outcome"]]
            ax.scatter(r["speed_m_s"], r["phi"], marker=m, color=c, s=90,
                       label=f"rubble: {r['outcome']}" if ("r", r["outcome"]) not in seen else None)
            seen.add(("r", r["outcome"]))
            if not r["published"]:
                continue
            m, c = style[r["published"]]
            ax.scatter(r["speed_m_s"], r["phi"], marker=m, facecolors="none", edgecolors=c, s=260, linewidths=1.5,
                       label=f"Geretshauser et al. 2013: {r['published']}" if ("p", r["published"]) not in seen
                       else None)
            seen.add(("p", r["published"]))
        ax.set_xscale("log")
        ax.set_xlabel("collision speed (m/s)")
        ax.set_ylabel("filling factor")
        ax.set_title(f"equal {a.radius * 100:g} cm aggregates, head-on", fontsize=9)
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
        save_figure(fig, plots)
    checks.finish(a.check)


if __name__ == "__main__":
    main()
