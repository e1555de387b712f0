#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Write a rubble state file as SWIFT initial conditions: the same particles
(positions shifted into a 50 m non-periodic box, velocities, masses,
densities, internal energies), smoothing lengths with rubble's kernel
support (2h) over Wendland C2's support-to-h ratio in SWIFT (1.936492), and
one SWIFT material id for all. With --flaws SWIFT_DIR, Weibull flaws for
SWIFT's tensile damage drawn with the same k and m as rubble's basalt
(k = 1e61 m^-3, m = 16) by the BasaltSphere example's seed_flaws.

  to_swift.py STATE.h5 OUT.hdf5 MATERIAL_ID [--flaws SWIFT_DIR]
"""
import argparse
import os
import sys

import h5py
import numpy as np

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("state")
ap.add_argument("out")
ap.add_argument("material_id", type=int)
ap.add_argument("--flaws", metavar="SWIFT_DIR", help="a planetary_mix_strength checkout (its seed_flaws)")
a = ap.parse_args()

GAMMA_WENDLAND_C2 = 1.936492
SHIFT, BOX = 25.0, 50.0
with h5py.File(a.state, "r") as f:
    p = f["PartType0"]
    x = p["Coordinates"][:] + SHIFT
    v, m, rho = p["Velocities"][:], p["Masses"][:], p["Density"][:]
    u, h = p["InternalEnergy"][:], p["SmoothingLength"][:]
    t = float(f["Header"].attrs["Time"])
n = len(x)
if x.min() < 0 or x.max() >= BOX:
    sys.exit(f"{a.state}: particles outside the {BOX} m box after the {SHIFT} m shift")
with h5py.File(a.out + ".tmp", "w") as g:
    hdr = g.create_group("Header")
    hdr.attrs["BoxSize"] = [BOX] * 3
    hdr.attrs["NumPart_Total"] = [n, 0, 0, 0, 0, 0]
    hdr.attrs["NumPart_Total_HighWord"] = [0] * 6
    hdr.attrs["NumPart_ThisFile"] = [n, 0, 0, 0, 0, 0]
    hdr.attrs["Time"] = t
    hdr.attrs["NumFilesPerSnapshot"] = 1
    hdr.attrs["MassTable"] = [0.0] * 6
    hdr.attrs["Flag_Entropy_ICs"] = [0] * 6
    hdr.attrs["Dimension"] = 3
    units = g.create_group("Units")
    for key, value in (("U_L", 100.0), ("U_M", 1000.0), ("U_t", 1.0), ("U_I", 1.0), ("U_T", 1.0)):
        name = {"U_L": "length", "U_M": "mass", "U_t": "time", "U_I": "current", "U_T": "temperature"}[key]
        units.attrs[f"Unit {name} in cgs ({key})"] = value
    q = g.create_group("PartType0")
    q["Coordinates"] = x
    q["Velocities"] = v.astype("f")
    q["Masses"] = m.astype("f")
    q["Density"] = rho.astype("f")
    q["SmoothingLength"] = (h * 2.0 / GAMMA_WENDLAND_C2).astype("f")
    q["InternalEnergy"] = np.maximum(u, 1e-3).astype("f")  # SWIFT's Tillotson wants u > 0
    q["ParticleIDs"] = np.arange(1, n + 1, dtype="u8")
    q["MaterialIDs"] = np.full(n, a.material_id, dtype="i4")
    if a.flaws:
        sys.path.insert(0, a.flaws + "/examples/Planetary/BasaltSphere")
        from makeIC import seed_flaws

        volume = float(np.sum(m / rho))
        nflaws, thresholds = seed_flaws(n, volume, 16.0, 1e61, 40, 12345, 100000)
        q["NumFlaws"] = nflaws.astype("i4")
        q["ActivationThresholds"] = thresholds.astype("f")
os.replace(a.out + ".tmp", a.out)
print(f"{a.out}: {n} particles at t = {t} s, material {a.material_id}" + (", with flaws" if a.flaws else ""))
