#!/usr/bin/env /usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The standing P wave of examples/elastic_wave against linear elasticity.

The mode amplitude a(t), the mass-weighted projection of v_x on
sin(2 pi x / L), follows A cos(c_p k t) with c_p = sqrt((K + 4 mu/3)/rho)
(uniaxial strain; the bulk sound speed sqrt(K/rho) is 22 % lower, so a
missing shear term cannot pass). This reads every state, interpolates the
two zero crossings of a(t) (at L/(4 c_p) and 3L/(4 c_p)), takes the wave
speed as L / (2 (t_2 - t_1)), and checks the total energy (kinetic plus
internal: the stress work goes into u). With --check it asserts the speed,
the first crossing and the energy drift against bounds 1.5 times the
errors measured at 120 particles per wavelength (README.md), as the
verification test Strength.ElasticWaveTravelsAtThePWaveSpeed does with its
own tolerances.

Usage: plot.py RUN_DIR [--png FILE] [--check]
"""
import argparse
import glob
import os
import sys

import h5py
import numpy as np

L = 1.0  # m
CP = np.sqrt((50e9 + 4.0 / 3.0 * 25e9) / 2700.0)  # elastic_wave.toml's K, mu, rho0
BOUNDS = {"speed": 2.0e-4, "first zero": 2.0e-4, "energy": 2.2e-4}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--png", help="write the figure here (default RUN_DIR/elastic_wave.png)")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    states = sorted(glob.glob(os.path.join(args.run_dir, "state_*.h5")))
    if len(states) < 3:
        print(f"plot.py: too few state_*.h5 in {args.run_dir}: run rubble hydro run "
              "examples/elastic_wave/elastic_wave.toml first", file=sys.stderr)
        return 2
    t, a, energy = [], [], []
    for path in states:
        with h5py.File(path, "r") as f:
            p = f["PartType0"]
            x, v, m, u = p["Coordinates"][()][:, 0], p["Velocities"][()], p["Masses"][()], p["InternalEnergy"][()]
            t.append(float(f["Header"].attrs["Time"]))
        s = np.sin(2 * np.pi * x / L)
        a.append(np.sum(m * v[:, 0] * s) / np.sum(m * s * s))
        energy.append(np.sum(0.5 * m * np.sum(v * v, axis=1)) + np.sum(m * u))
    t, a, energy = np.array(t), np.array(a), np.array(energy)
    zeros = [t[i] + (t[i + 1] - t[i]) * a[i] / (a[i] - a[i + 1]) for i in range(len(a) - 1) if (a[i] > 0) != (a[i + 1] > 0)]
    drift = np.max(np.abs(energy - energy[0])) / energy[0]
    print(f"{len(states)} states; zero crossings of the mode at {', '.join(f'{1e6 * z:.2f} us' for z in zeros)} "
          f"(exact {1e6 * L / (4 * CP):.2f} and {1e6 * 3 * L / (4 * CP):.2f} us); energy drift {drift:.2e}")
    errors = {"energy": drift}
    if len(zeros) >= 2:
        c = L / (2 * (zeros[1] - zeros[0]))
        errors["speed"] = abs(c / CP - 1)
        errors["first zero"] = abs(zeros[0] / (L / (4 * CP)) - 1)
        print(f"wave speed {c:.1f} m/s, c_p = {CP:.1f} m/s ({100 * (c / CP - 1):+.4f} %), "
              f"first crossing {100 * (zeros[0] / (L / (4 * CP)) - 1):+.4f} %")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.0, 3.6))
        te = np.linspace(0, t[-1], 400)
        ax.plot(1e6 * te, np.cos(2 * np.pi * CP * te / L), "-", lw=1.2, label=r"linear elasticity, $c_p$")
        ax.plot(1e6 * te, np.cos(2 * np.pi * CP * te / L / np.sqrt(1 + 4.0 / 3.0 * 25 / 50)), ":", lw=1,
                label=r"bulk sound speed $\sqrt{K/\rho}$ (no shear)")
        ax.plot(1e6 * t, a / a[0], "o", ms=3, label="rubble, 120 particles per wavelength")
        ax.axhline(0, color="0.7", lw=0.5)
        ax.set_xlabel(r"t [$\mu$s]")
        ax.set_ylabel("mode amplitude / A")
        ax.set_title("Standing P wave in an elastic column")
        ax.legend(fontsize=7)
        png = args.png or os.path.join(args.run_dir, "elastic_wave.png")
        fig.tight_layout()
        fig.savefig(png, dpi=130)
        print(f"wrote {png}")
    except ImportError:
        print("plot.py: matplotlib is not installed; no figure (apt-get install python3-matplotlib)")
    if args.check:
        if len(zeros) < 2:
            print(f"FAIL: the mode crossed zero {len(zeros)} times (2 expected by t = 0.8 L/c_p)")
            return 1
        bad = [k for k in BOUNDS if not errors[k] <= BOUNDS[k]]
        for k in bad:
            print(f"FAIL: the {k} error {errors[k]:.3g} exceeds {BOUNDS[k]:.3g}")
        if bad:
            return 1
        print(f"speed, first crossing and energy within their bounds {BOUNDS}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
