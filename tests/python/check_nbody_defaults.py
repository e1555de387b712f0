#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""workflows/nbody/master.toml against the N-body configuration reader.

master.toml says it lists every key of an N-body configuration with its
default. This runs `rubble nbody run` on small configurations that between
them read every conditional key (the bounce model; the soft model with
cohesion), takes the resolved configuration each writes
(config.resolved.toml: every key the reader asked for, with the value it
used), and checks, for [gravity], [integrator], [collisions] and [run]:
- every key the reader resolved appears in master.toml (as a key line, or
  as a commented "# key = value" line), a collision model's keys under its
  "# <model> only:" heading;
- every key line that is not commented out carries the default the code
  uses, unless the small configuration set that key itself;
- a commented line carries the default too, unless its comment says the
  value is an example ("default:" or "required" in it).
It also checks the registered collision models (`rubble nbody models
--tsv`, from each model's parameter list) against master.toml: each model's
keys are exactly those under its heading, with the same defaults.
Usage: check_nbody_defaults.py RUBBLE MASTER_TOML WORK_DIR
"""
import os
import re
import subprocess
import sys
import tomllib

SECTIONS = ["gravity", "integrator", "collisions", "run"]
HEAD = """
[initial]
kind = "kepler"
mass = "1e11 kg"
body_radius = "10 m"
semi_major_axis = "1 km"
[run]
duration = "10 s"
"""
CONFIGS = {
    "soft": ("[collisions]\nmodel = \"soft\"\nyoungs_modulus = \"1e7 Pa\"\ncohesion = true\n"
             "cohesion_youngs_modulus = \"1e6 Pa\"\n",
             {"collisions.model", "collisions.youngs_modulus", "collisions.cohesion",
              "collisions.cohesion_youngs_modulus", "run.duration"}),
    "bounce": ("[collisions]\nmodel = \"bounce\"\n", {"collisions.model", "run.duration"}),
}
UNITS = {"s": 1.0, "h": 3600.0, "Pa": 1.0, "m": 1.0, "kg": 1.0}


def master_lines(path):
    """{(section.key, model): (value text, commented, comment)} from master.toml;
    model is the "# <model> only:" heading a [collisions] key sits under (None
    for keys of every model)."""
    out, section, model = {}, None, None
    for line in open(path, encoding="utf-8"):
        m = re.match(r"^\[([a-z_.]+)\]", line)
        if m:
            section, model = m.group(1), None
            continue
        m = re.match(r"^#\s*([a-z_]+) only:", line)
        if m and section == "collisions":
            model = m.group(1)
            continue
        m = re.match(r"^(#\s*)?([A-Za-z_][A-Za-z_0-9]*)\s*=\s*(\"[^\"]*\"|[^#\s]+)\s*(#.*)?$", line.rstrip("\n"))
        if m and section in SECTIONS:
            out[(f"{section}.{m.group(2)}", model)] = (m.group(3), bool(m.group(1)), m.group(4) or "")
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


def code_default(text):
    """A default as `rubble nbody models --tsv` prints it."""
    if text in ("true", "false"):
        return text == "true"
    try:
        return float(text)
    except ValueError:
        return text


def main():
    rubble, master, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    doc = master_lines(master)
    failures, compared = [], 0
    for model, (extra, given) in CONFIGS.items():
        cfg = os.path.join(work, f"{model}.toml")
        with open(cfg, "w", encoding="utf-8") as f:
            f.write(HEAD + extra)
        out = os.path.join(work, f"out_{model}")
        r = subprocess.run([rubble, "nbody", "run", cfg, "--out", out, "--threads", "1"], capture_output=True,
                           text=True)
        if r.returncode != 0:
            print(r.stdout[-2000:], r.stderr[-2000:])
            print(f"FAIL: rubble nbody run on the {model} configuration failed")
            return 1
        with open(os.path.join(out, "config.resolved.toml"), "rb") as f:
            resolved = tomllib.load(f)
        for section in SECTIONS:
            for key, value in resolved.get(section, {}).items():
                name = f"{section}.{key}"
                entry = doc.get((name, None)) or doc.get((name, model))
                if entry is None:
                    failures.append(f"{name} ({model} configuration): resolved by the reader (default {value!r}) "
                                    f"but not in {master}" + (f" under '# {model} only:'" if section == "collisions"
                                                              else ""))
                    continue
                text, commented, comment = entry
                if name in given or (commented and ("default:" in comment or "required" in comment)):
                    continue
                compared += 1
                if not same(value_of(text), value):
                    failures.append(f"{name} ({model}): {master} says {text}, the code's default is {value!r}")
    # The registry: each collision model's keys are those under its heading.
    out = subprocess.run([rubble, "nbody", "models", "--tsv"], check=True, capture_output=True, text=True).stdout
    registry = {}
    for line in out.splitlines():
        table, model, key, unit, fallback = line.split("\t")
        keys = registry.setdefault(model, {})
        if key:
            keys[key] = fallback
    for model, keys in sorted(registry.items()):
        listed = {name.split(".", 1)[1]: v for (name, m), v in doc.items() if m == model}
        for key in sorted(set(keys) | set(listed)):
            if key not in listed:
                failures.append(f"collisions model '{model}': key '{key}' (default {keys[key]}) is not under "
                                f"'# {model} only:' in {master}")
            elif key not in keys:
                failures.append(f"collisions model '{model}': {master} lists '{key}', which the model does not read")
            elif keys[key] != "required" and "required" not in listed[key][2]:
                compared += 1
                if not same(value_of(listed[key][0]), code_default(keys[key])):
                    failures.append(f"collisions model '{model}': key '{key}' defaults to {keys[key]} in the code, "
                                    f"{listed[key][0]} in {master}")
    for f in failures:
        print("FAIL:", f)
    print(f"{compared} defaults compared ({len(registry)} collision models); {len(failures)} mismatches")
    return 1 if failures or compared == 0 or not registry else 0


if __name__ == "__main__":
    sys.exit(main())
