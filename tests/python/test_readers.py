#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The readers of the field open rubble files: h5py sees the Gadget header
fields that yt's Gadget HDF5 frontend reads, yt loads a rubble-state snapshot
with the right time, particle count, positions and units, and the XDMF sidecar
names datasets that exist.

Usage: test_readers.py DIR (the folder make_test_files wrote)."""
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

d = sys.argv[1]
state = os.path.join(d, "state.h5")
failures = []


def text(v):
    """Attribute strings are fixed-length (bytes in h5py), as Gadget and SWIFT write them."""
    return v.decode() if isinstance(v, bytes) else str(v)


def check(cond, what):
    if not cond:
        failures.append(what)


with h5py.File(state, "r") as f:
    h = f["Header"].attrs
    # What yt's GadgetHDF5Dataset reads from /Header (yt 4.x _get_hvals and
    # _parse_parameter_file): NumFilesPerSnapshot, MassTable, Time, BoxSize,
    # NumPart_ThisFile / NumPart_Total; OmegaLambda = 0 marks a
    # non-cosmological run, so Time is physical time.
    for key in ["NumPart_ThisFile", "NumPart_Total", "NumPart_Total_HighWord", "MassTable", "Time",
                "Redshift", "BoxSize", "NumFilesPerSnapshot", "Omega0", "OmegaLambda", "HubbleParam",
                "Dimension", "Code", "Format", "FormatVersion"]:
        check(key in h, f"/Header lacks {key}")
    check(len(h["NumPart_ThisFile"]) == 6 and h["NumPart_ThisFile"][0] == 64, "NumPart_ThisFile")
    check(len(h["MassTable"]) == 6, "MassTable has 6 entries")
    check(isinstance(h["Code"], bytes), "Code is a fixed-length string (yt decodes it)")
    check(text(h["Code"]) == "rubble" and text(h["Format"]) == "rubble-state", "Code/Format")
    check(h["OmegaLambda"] == 0.0, "OmegaLambda is 0 (not cosmological)")
    u = f["Units"].attrs
    check(u["UnitLength_in_cm"] == 100.0 and u["UnitMass_in_g"] == 1000.0, "SI units in Gadget terms")
    p0 = f["PartType0"]
    check(p0["Coordinates"].shape == (64, 3), "Coordinates shape")
    check(text(p0["Density"].attrs["units"]) == "kg/m^3", "Density units")
    check("Constants" not in f, "no /Constants group (OWLS/Eagle frontend would claim the file)")

# yt itself (Debian's python3-yt).
import yt  # noqa: E402

yt.set_log_level(40)
# yt's Gadget frontend takes the units as unit_base (it does not read /Units
# itself); the file's Gadget-named /Units attributes are exactly that.
with h5py.File(state, "r") as f:
    unit_base = {k: float(f["Units"].attrs[k])
                 for k in ("UnitLength_in_cm", "UnitMass_in_g", "UnitVelocity_in_cm_per_s")}
    half = float(f["Header"].attrs["BoxSize"]) / 2 + 1.0  # origin-centred, not periodic
ds = yt.load(state, unit_base=unit_base, bounding_box=[[-half, half]] * 3)
check(type(ds).__name__ == "GadgetHDF5Dataset", f"yt frontend is {type(ds).__name__}")
check(abs(float(ds.current_time.to("s")) - 0.25) < 1e-12, f"yt time {ds.current_time}")
ad = ds.all_data()
pos = ad["PartType0", "Coordinates"].to("m").value
check(pos.shape == (64, 3), f"yt sees {pos.shape} positions")
with h5py.File(state, "r") as f:
    ref = f["PartType0/Coordinates"][...]
order = np.lexsort(pos.T)
check(np.allclose(pos[order], ref[np.lexsort(ref.T)]), "yt positions equal the file's, in metres")
mass = ad["PartType0", "Masses"].to("kg").value
check(np.allclose(np.sort(mass), 2700.0), "yt masses in kg")

# XDMF sidecar: each DataItem names an existing dataset of the stated shape.
tree = ET.parse(os.path.join(d, "state.xmf"))
items = tree.getroot().iter("DataItem")
with h5py.File(state, "r") as f:
    n = 0
    for it in items:
        fname, path = it.text.strip().split(":")
        dims = tuple(int(x) for x in it.attrib["Dimensions"].split())
        check(fname == "state.h5", f"XDMF references {fname}")
        check(path in f and f[path].shape == dims, f"XDMF {path} {dims}")
        n += 1
    check(n == len(f["PartType0"]), f"XDMF lists {n} of {len(f['PartType0'])} datasets")

if failures:
    for m in failures:
        print("FAIL:", m)
    sys.exit(1)
print("readers: h5py, yt and XDMF checks passed")
