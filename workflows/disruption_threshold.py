#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The catastrophic disruption threshold Q*_D of basalt in the strength regime.

For each target radius R: a basalt sphere struck head-on by a basalt
projectile at one speed, run through the fragmentation phase (`rubble hydro
run`), its fragments found (`rubble handoff`: friends-of-friends of the
particles that are not fully damaged), and the projectile mass bisected (in
log mass, with the secant step of the Illinois method) until the largest
remnant holds half of the target's mass. Q*_D = (m_p v^2 / 2) / M_t there,
interpolated in log between the two runs that bracket one half.

Every set-up is the same in units of R (the spacing R / per-radius, the
projectile resolved by its own spacing, the end time a fixed number of
sound crossings), so what changes with R is the physics: the Weibull flaw
population of the larger volume, and the strain rate. Self-gravity is left
out: at 10 m the escape speed is 1 cm/s against fragment speeds of metres
per second, and Benz & Asphaug (1999)'s curve is strength-dominated below
~100 m.

Compared with Benz & Asphaug (1999)'s fit Q*_D = Q0 (R/1 cm)^a + B rho
(R/1 cm)^b for basalt (--speed 3 or 5 km/s): the value at each radius and
the slope of log Q*_D against log R.

  disruption_threshold.py [--radii 0.1,1,10] [--per-radius 8] [--speed 3000]
      [--out DIR] [--rubble PATH] [--threads N] [--record CASE] [--check]
      [--plot FILE]

Writes DIR/runs.csv (every run) and DIR/qstar.csv (one row per radius),
prints a table and, with --check, exits 1 when a comparison fails (each
failure printed). --record writes $RUBBLE_VALIDATION_RECORDS/CASE.json and
CASE.png (the plot) for docs/validation.md (workflows/validate.sh).
"""
import argparse
import math
import os
import subprocess
import sys
import time

import h5py
import numpy as np

from validation_checks import Checks, plot_paths, save_figure, write_csv

# Benz & Asphaug (1999), Table III: basalt, Q*_D in erg/g with R in cm,
# rho in g/cm^3 (Q0 erg/g, a, B erg cm^3/g^2, b).
BA99 = {3000.0: (3.5e7, -0.38, 0.3, 1.36), 5000.0: (9.0e7, -0.36, 0.5, 1.36)}
RHO_BA99 = 2.7  # g/cm^3


def ba99_qstar(radius_m, speed):
    q0, a, b_coef, b = BA99[speed]
    r_cm = radius_m * 100.0
    return (q0 * r_cm**a + b_coef * RHO_BA99 * r_cm**b) * 1e-4  # erg/g -> J/kg


def ba99_slope(radius_lo, radius_hi, speed):
    return math.log(ba99_qstar(radius_hi, speed) / ba99_qstar(radius_lo, speed)) / math.log(radius_hi / radius_lo)


SCENE = """# Disruption threshold run (workflows/disruption_threshold.py)
[run]
name = "{name}"
end_time = "{end_time!r} s"
seed = {seed}

[output]
every = "{every!r} s"

[numerics]
neighbour_limit = 2

[materials.basalt]
base = "basalt"
rho0 = "2700 kg/m^3"
rho_limit = 0.95

[materials.basalt.strength]
model = "von_mises"
cohesion = "3.5 GPa"

[materials.basalt.fracture]
model = "grady_kipp"
weibull_k = "{weibull_k!r} m^-3"
weibull_m = {weibull_m!r}

[bodies.target]
shape = "sphere"
radius = "{radius!r} m"
material = "basalt"
spacing = "{spacing!r} m"
lattice = "hcp"

[bodies.projectile]
shape = "sphere"
radius = "{proj_radius!r} m"
material = "basalt"
spacing = "{proj_spacing!r} m"
lattice = "hcp"

[bodies.projectile.impact]
target = "target"
angle = "{angle!r} deg"
speed = "{speed!r} m/s"
gap = "{gap!r} m"
"""


class Runner:
    def __init__(self, args):
        self.args = args
        self.rows = []

    def largest_fraction(self, radius, ratio, tag):
        """Runs one impact of a projectile of ratio * M_t and returns (largest
        remnant / M_t at the end, Q in J/kg); the run's row (with the change of
        the largest remnant over the run's last third and the wall time) goes
        to self.rows."""
        a = self.args
        spacing = radius / a.per_radius
        proj_radius = radius * ratio ** (1.0 / 3.0)
        # The projectile resolved by its own spacing (at least ~70 particles
        # on the hcp lattice), never coarser than the target's.
        proj_spacing = min(spacing, proj_radius / 2.3)
        end_time = a.crossings * 2.0 * radius / a.sound_speed
        name = f"qstar_R{radius:g}_{tag}"
        work = os.path.join(a.out, name)
        os.makedirs(work, exist_ok=True)
        scene = os.path.join(work, "scene.toml")
        with open(scene, "w") as f:
            f.write(SCENE.format(name=name, end_time=end_time, every=end_time / 3.0, seed=a.seed,
                                 weibull_k=a.weibull_k, weibull_m=a.weibull_m, radius=radius, spacing=spacing,
                                 proj_radius=proj_radius, proj_spacing=proj_spacing, angle=a.angle,
                                 speed=a.speed, gap=0.05 * spacing))
        start = time.time()
        cmd = [a.rubble, "hydro", "run", scene, "--out", os.path.join(work, "run")]
        if a.threads:
            cmd += ["--threads", str(a.threads)]
        log = os.path.join(work, "hydro.log")
        with open(log, "w") as f:
            if subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT).returncode != 0:
                sys.exit(f"FAIL: {' '.join(cmd)} (log: {log}):\n" + "".join(open(log).readlines()[-15:]))
        fractions = []
        for k in (2, 3):  # two thirds of the run and its end
            state = os.path.join(work, "run", f"state_{k:04d}.h5")
            frag = os.path.join(work, f"fragments_{k}.h5")
            hlog = os.path.join(work, f"handoff_{k}.log")
            with open(hlog, "w") as f:
                if subprocess.run([a.rubble, "handoff", state, "--out", frag], stdout=f,
                                  stderr=subprocess.STDOUT).returncode != 0:
                    sys.exit(f"FAIL: rubble handoff {state} (log: {hlog}):\n" + open(hlog).read()[-2000:])
            with h5py.File(state) as s, h5py.File(frag) as fr:
                p = s["PartType0"]
                m, body = p["Masses"][:], p["BodyIDs"][:]
                for key in ("Coordinates", "Velocities", "InternalEnergy"):
                    if not np.isfinite(p[key][:]).all():
                        sys.exit(f"FAIL: {key} not finite in {state}")
                # Bodies are numbered by name: projectile 0, target 1.
                m_target, m_proj = m[body == 1].sum(), m[body == 0].sum()
                fractions.append(fr["Fragments/Masses"][:].max() / m_target)
        wall = time.time() - start
        q = 0.5 * m_proj * a.speed**2 / m_target
        change = abs(fractions[1] - fractions[0])
        self.rows.append({"radius_m": radius, "projectile_ratio": m_proj / m_target, "Q_J_per_kg": q,
                          "largest_fraction": fractions[1], "change_last_third": change, "wall_s": round(wall, 1),
                          "particles": int(m.size)})
        print(f"  R = {radius:g} m, m_p/M_t = {m_proj / m_target:.4g}: Q = {q:.4g} J/kg, largest remnant "
              f"{fractions[1]:.4f} of the target (changed {change:.4f} over the last third), {wall:.0f} s",
              flush=True)
        return fractions[1], q

    def qstar(self, radius):
        """Bisects log(m_p) for a largest remnant of half the target."""
        a = self.args
        ratio0 = 2.0 * ba99_qstar(radius, a.speed) / a.speed**2
        lo, hi = math.log(ratio0 / a.start_factor), math.log(ratio0 * a.start_factor)
        f_lo, q_lo = self.largest_fraction(radius, math.exp(lo), "a")
        f_hi, q_hi = self.largest_fraction(radius, math.exp(hi), "b")
        tries = 0
        while f_lo < 0.5 and tries < 4:  # too strong even at the low end: step down
            hi, f_hi, q_hi = lo, f_lo, q_lo
            lo -= math.log(8.0)
            f_lo, q_lo = self.largest_fraction(radius, math.exp(lo), f"lo{tries}")
            tries += 1
        while f_hi > 0.5 and tries < 4:
            lo, f_lo, q_lo = hi, f_hi, q_hi
            hi += math.log(8.0)
            f_hi, q_hi = self.largest_fraction(radius, math.exp(hi), f"hi{tries}")
            tries += 1
        if not (f_lo >= 0.5 >= f_hi):
            sys.exit(f"FAIL: R = {radius} m: no projectile mass brackets a largest remnant of one half "
                     f"({math.exp(lo):.3g}: {f_lo:.3f}, {math.exp(hi):.3g}: {f_hi:.3f})")
        side = 0
        for it in range(a.iterations):
            if hi - lo < math.log(1.0 + a.bracket):
                break
            # Illinois: the secant in log(m_p), with the retained end's
            # residual halved when the same end is kept twice.
            g_lo, g_hi = f_lo - 0.5, f_hi - 0.5
            x = hi - g_hi * (hi - lo) / (g_hi - g_lo) if g_lo != g_hi else 0.5 * (lo + hi)
            x = min(max(x, lo + 0.1 * (hi - lo)), hi - 0.1 * (hi - lo))
            f, q = self.largest_fraction(radius, math.exp(x), f"i{it}")
            if f >= 0.5:
                lo, f_lo, q_lo = x, f, q
                if side == -1:
                    f_hi = 0.5 + 0.5 * (f_hi - 0.5)
                side = -1
            else:
                hi, f_hi, q_hi = x, f, q
                if side == 1:
                    f_lo = 0.5 + 0.5 * (f_lo - 0.5)
                side = 1
        # Q*_D between the bracket's runs, log-linear in the largest fraction
        # (with their measured fractions, not the Illinois-scaled ones).
        runs = {r["Q_J_per_kg"]: r["largest_fraction"] for r in self.rows if r["radius_m"] == radius}
        fl, fh = runs[q_lo], runs[q_hi]
        t = (fl - 0.5) / (fl - fh) if fl != fh else 0.5
        return math.exp(math.log(q_lo) + t * (math.log(q_hi) - math.log(q_lo))), q_lo, q_hi


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--radii", default="0.1,1,10", help="target radii in m (comma-separated)")
    ap.add_argument("--per-radius", type=float, default=8.0, help="target particles per radius (spacing R/N)")
    ap.add_argument("--speed", type=float, default=3000.0, choices=sorted(BA99), help="impact speed, m/s")
    ap.add_argument("--angle", type=float, default=0.0, help="impact angle from the normal, deg")
    ap.add_argument("--weibull-k", type=float, default=4e35, help="Weibull k, m^-3 (Benz & Asphaug 1999 basalt)")
    ap.add_argument("--weibull-m", type=float, default=9.0, help="Weibull m (Benz & Asphaug 1999 basalt)")
    ap.add_argument("--crossings", type=float, default=4.0, help="run length in sound crossings of the diameter")
    ap.add_argument("--sound-speed", type=float, default=3145.0, help="bulk sound speed sqrt(A/rho0), m/s")
    ap.add_argument("--start-factor", type=float, default=2.5,
                    help="the first bracket: the fit's projectile mass divided and multiplied by this")
    ap.add_argument("--bracket", type=float, default=0.15, help="stop when the bracket's mass ratio is below 1+this")
    ap.add_argument("--iterations", type=int, default=6, help="bisection steps at most per radius")
    ap.add_argument("--factor", type=float, default=2.0,
                    help="asserted: Q*_D within this factor of the fit (1.5 x the largest miss measured, in log: "
                         "0.64 of the fit at 8 and at 12 per radius)")
    ap.add_argument("--slope-tolerance", type=float, default=0.04,
                    help="asserted: the slope within this of the fit's (1.5 x the miss measured: 0.027 at 8 per "
                         "radius; the validation case at 12, 0.056, passes 0.085)")
    ap.add_argument("--seed", type=int, default=1999)
    ap.add_argument("--out", default="disruption_threshold")
    ap.add_argument("--rubble", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "bin",
                                                     "rubble"))
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--record", help="validation case name: write $RUBBLE_VALIDATION_RECORDS/CASE.json")
    ap.add_argument("--check", action="store_true", help="exit 1 when a comparison fails")
    ap.add_argument("--plot", help="write the Q*_D(R) plot with the published curve here")
    a = ap.parse_args()
    radii = [float(r) for r in a.radii.split(",")]
    os.makedirs(a.out, exist_ok=True)
    start = time.time()
    runner = Runner(a)
    results = []
    for r in radii:
        print(f"R = {r:g} m ({a.per_radius:g} particles per radius, {a.speed:g} m/s, {a.angle:g} deg):", flush=True)
        q, q_lo, q_hi = runner.qstar(r)
        results.append({"radius_m": r, "qstar_J_per_kg": q, "bracket_lo": q_lo, "bracket_hi": q_hi,
                        "ba99_J_per_kg": ba99_qstar(r, a.speed), "ratio_to_ba99": q / ba99_qstar(r, a.speed)})
    wall = time.time() - start
    write_csv(os.path.join(a.out, "runs.csv"), runner.rows)
    write_csv(os.path.join(a.out, "qstar.csv"), results)
    print(f"\n{'R (m)':>8} {'Q*_D (J/kg)':>12} {'bracket':>19} {'BA99 fit':>10} {'ratio':>7}")
    for x in results:
        print(f"{x['radius_m']:8g} {x['qstar_J_per_kg']:12.4g} {x['bracket_lo']:9.4g}-{x['bracket_hi']:<9.4g} "
              f"{x['ba99_J_per_kg']:10.4g} {x['ratio_to_ba99']:7.3f}")
    logs = np.log([x["radius_m"] for x in results])
    logq = np.log([x["qstar_J_per_kg"] for x in results])
    slope = float(np.polyfit(logs, logq, 1)[0]) if len(results) > 1 else float("nan")
    slope_ref = ba99_slope(radii[0], radii[-1], a.speed) if len(results) > 1 else float("nan")
    print(f"slope d log Q*_D / d log R = {slope:.3f} (Benz & Asphaug 1999 between these radii: {slope_ref:.3f}); "
          f"{len(runner.rows)} runs in {wall:.0f} s")

    checks = Checks()
    check = checks.add  # (quantity, measured, reference, bound, ok)
    ref = f"Benz & Asphaug 1999 fit, basalt, {a.speed / 1000:g} km/s:"
    for x in results:
        lo, hi = x["ba99_J_per_kg"] / a.factor, x["ba99_J_per_kg"] * a.factor
        check(f"Q*_D at R = {x['radius_m']:g} m (J/kg)", x["qstar_J_per_kg"], f"{ref} {x['ba99_J_per_kg']:.4g}",
              f"{lo:.4g}-{hi:.4g}", lo <= x["qstar_J_per_kg"] <= hi)
    if len(results) > 1:
        tol = a.slope_tolerance
        check("slope of log Q*_D against log R", slope, f"{ref} {slope_ref:.3f}",
              f"{slope_ref - tol:.3f} to {slope_ref + tol:.3f}", abs(slope - slope_ref) <= tol)
    for x in results:
        rows = [r for r in runner.rows if r["radius_m"] == x["radius_m"]]
        worst = max(r["change_last_third"] for r in rows)
        check(f"R = {x['radius_m']:g} m: largest change of a largest remnant over a run's last third", worst,
              "fragmentation over:", "(reported)", None)
    res = f"{a.per_radius:g} particles per target radius ({max(r['particles'] for r in runner.rows)} particles)"
    records = checks.write(a.record, res)
    plots = plot_paths(a.plot, records, a.record)
    if plots:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4.2))
        rr = np.logspace(math.log10(min(radii)) - 0.5, math.log10(max(radii)) + 0.5, 100)
        ax.loglog(rr, [ba99_qstar(r, a.speed) for r in rr], "k-", label=f"Benz & Asphaug 1999 fit ({a.speed / 1000:g} km/s)")
        ax.fill_between(rr, [ba99_qstar(r, a.speed) / a.factor for r in rr],
                        [ba99_qstar(r, a.speed) * a.factor for r in rr], color="0.85",
                        label=f"the asserted band (x/÷ {a.factor:g})")
        ax.loglog([x["radius_m"] for x in results], [x["qstar_J_per_kg"] for x in results], "o", color="C3",
                  label=f"rubble, {a.per_radius:g} per radius")
        ax.set_xlabel("target radius R (m)")
        ax.set_ylabel("Q*_D (J/kg)")
        ax.legend(fontsize=8)
        save_figure(fig, plots)
    checks.finish(a.check)


if __name__ == "__main__":
    main()
