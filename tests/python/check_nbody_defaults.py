#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""workflows/nbody/master.toml against the N-body configuration reader.

master.toml says it lists every key of an N-body configuration with its
default. This runs `rubble nbody run` on a small configuration that reads
every conditional key too (the soft model with cohesion), takes the resolved
configuration it writes (config.resolved.toml: every key the reader asked
for, with the value it used), and checks, for [gravity], [integrator],
[collisions] and [run]:
- every key the reader resolved appears in master.toml (as a key line, or
  as a commented "# key = value" line);
- every key line that is not commented out carries the default the code
  uses, unless the small configuration set that key itself;
- a commented line carries the default too, unless its comment says the
  value is an example ("default:" or "required" in it).
Usage: check_nbody_defaults.py RUBBLE MASTER_TOML WORK_DIR
"""
import os
import re
import subprocess
import sys
import tomllib

SECTIONS = ["gravity", "integrator", "collisions", "run"]
CONFIG = """
[initial]
kind = "kepler"
mass = "1e11 kg"
body_radius = "10 m"
semi_major_axis = "1 km"
[collisions]
model = "soft"
youngs_modulus = "1e7 Pa"
cohesion = true
cohesion_youngs_modulus = "1e6 Pa"
[run]
duration = "10 s"
"""
SET = {"collisions.model", "collisions.youngs_modulus", "collisions.cohesion", "collisions.cohesion_youngs_modulus",
       "run.duration"}
UNITS = {"s": 1.0, "h": 3600.0, "Pa": 1.0, "m": 1.0, "kg": 1.0}


def master_lines(path):
    """{section.key: (value text, commented, comment)} from master.toml."""
    out, section = {}, None
    for line in open(path, encoding="utf-8"):
        m = re.match(r"^\[([a-z_.]+)\]", line)
        if m:
            section = m.group(1)
            continue
        m = re.match(r"^(#\s*)?([A-Za-z_][A-Za-z_0-9]*)\s*=\s*(\"[^\"]*\"|[^#\s]+)\s*(#.*)?$", line.rstrip("\n"))
        if m and section in SECTIONS:
            out[f"{section}.{m.group(2)}"] = (m.group(3), bool(m.group(1)), m.group(4) or "")
    return out


def value_of(text):
    """A TOML value as written in master.toml, numbers with units in SI."""
    if text.startswith('"'):
        inner = text.strip('"')
        m = re.match(r"^([-+0-9.eE]+)\s*([A-Za-z/^0-9-]*)$", inner)
        if m and m.group(2) in UNITS:
            return float(m.group(1)) * UNITS[m.group(2)]
        return inner
    return tomllib.loads(f"v = {text}")["v"]


def same(a, b):
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return abs(a - b) <= 1e-12 * max(abs(a), abs(b), 1e-300)
    return a == b


def main():
    rubble, master, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    cfg = os.path.join(work, "defaults.toml")
    with open(cfg, "w", encoding="utf-8") as f:
        f.write(CONFIG)
    out = os.path.join(work, "out")
    r = subprocess.run([rubble, "nbody", "run", cfg, "--out", out, "--threads", "1"], capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout[-2000:], r.stderr[-2000:])
        print("FAIL: rubble nbody run on the defaults configuration failed")
        return 1
    with open(os.path.join(out, "config.resolved.toml"), "rb") as f:
        resolved = tomllib.load(f)
    doc = master_lines(master)
    failures, compared = [], 0
    for section in SECTIONS:
        for key, value in resolved.get(section, {}).items():
            name = f"{section}.{key}"
            if name not in doc:
                failures.append(f"{name}: resolved by the reader (default {value!r}) but not in {master}")
                continue
            text, commented, comment = doc[name]
            if name in SET or (commented and ("default:" in comment or "required" in comment)):
                continue
            compared += 1
            if not same(value_of(text), value):
                failures.append(f"{name}: {master} says {text}, the code's default is {value!r}")
    for f in failures:
        print("FAIL:", f)
    print(f"{compared} defaults compared; {len(failures)} mismatches")
    return 1 if failures or compared == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
