#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""docs/orbits.md's sweep configuration against the sweep reader.

docs/orbits.md ("### Sweep configuration") shows every key of a sweep
configuration in one TOML block. This runs `rubble orbits sweep` on two
minimal configurations (orbits drawn from a population; an explicit orbit
list), takes the resolved configuration each writes (config.resolved.toml:
every key the reader asked for, with the value it used), and checks:
- every key the reader resolved appears in the block;
- every key in the block is one the reader resolves;
- the block's value is the code's default, unless its comment gives the
  default ("default: VALUE", which is compared instead) or says the value
  is an example or required ("example", "required" in the comment), or the
  minimal configuration set the key itself;
and the table of each propagation model's keys (the rows `| model | key |
unit | default |` after the block) against `rubble orbits models --tsv`,
both ways, with their units and defaults (a default cell may add
alternatives in parentheses).
Usage: check_orbits_sweep_keys.py RUBBLE DOCS_ORBITS_MD WORK_DIR
"""
import os
import re
import subprocess
import sys
import tomllib

COMMON = """
[cloud]
parametric = "count=20,speed=20 m/s,sigma=0.5,cone=45"
[search]
azimuth_step_deg = 90
elevation_step_deg = 90
starts = 1
max_iterations = 2
"""
CONFIGS = {
    "population": ("[population]\norbits = 1\n" + COMMON,
                   {"cloud.parametric", "search.azimuth_step_deg", "search.elevation_step_deg", "search.starts",
                    "search.max_iterations", "population.orbits"}),
    "orbits": ("[orbits]\na_au = [0.968]\ne = [0.0242]\ni_deg = [7.309]\n" + COMMON,
               {"cloud.parametric", "search.azimuth_step_deg", "search.elevation_step_deg", "search.starts",
                "search.max_iterations", "orbits.a_au", "orbits.e", "orbits.i_deg"}),
}
UNITS = {"s": 1.0, "min": 60.0, "h": 3600.0, "d": 86400.0, "m": 1.0, "km": 1e3}


def documented(path):
    """{section.key: (value text, comment)} from the TOML block under the heading."""
    text = open(path, encoding="utf-8").read()
    m = re.search(r"### Sweep configuration\s*\n+```toml\n(.*?)```", text, re.S)
    if not m:
        return None
    out, section = {}, ""
    for line in m.group(1).splitlines():
        h = re.match(r"^\[([a-z_]+)\]", line)
        if h:
            section = h.group(1)
            continue
        k = re.match(r"^([A-Za-z_][A-Za-z_0-9]*)\s*=\s*(\[[^\]]*\]|\"[^\"]*\"|[^#\s]+)\s*(#.*)?$", line)
        if k:
            name = f"{section}.{k.group(1)}" if section else k.group(1)
            out[name] = (k.group(2), k.group(3) or "")
    return out


def si(v):
    """A TOML value as docs write it, quantities ("2 d", "1 km") in SI."""
    if isinstance(v, list):
        return [si(x) for x in v]
    if isinstance(v, str):
        m = re.match(r"^([-+0-9.eE]+)\s*([A-Za-z]+)$", v)
        if m and m.group(2) in UNITS:
            return float(m.group(1)) * UNITS[m.group(2)]
    return v


def same(a, b):
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return abs(a - b) <= 1e-12 * max(abs(a), abs(b), 1e-300)
    return a == b


def model_table(path):
    """{(model, key): (unit, default)} from the table of each propagation model's keys."""
    text = open(path, encoding="utf-8").read()
    out = {}
    for m in re.finditer(r"^\| ([a-z-]+) \| ([a-z_]+) \| ([^|]+) \| ([^|]+) \|$", text, re.M):
        if m.group(1) in ("model",):
            continue
        out[(m.group(1), m.group(2))] = (m.group(3).strip(), re.sub(r"\s*\(.*\)$", "", m.group(4).strip()))
    return out


def check_models(rubble, docs):
    r = subprocess.run([rubble, "orbits", "models", "--tsv"], capture_output=True, text=True)
    if r.returncode != 0:
        return [f"rubble orbits models --tsv failed: {r.stderr[-500:]}"]
    code = {}
    for line in r.stdout.splitlines():
        table, model, key, unit, default = line.split("\t")
        code[(model, key)] = (unit, default)
    doc = model_table(docs)
    failures = []
    for k in sorted(set(code) | set(doc)):
        if k not in doc:
            failures.append(f"propagation model {k[0]} reads {k[1]}, which the table of {docs} does not list")
        elif k not in code:
            failures.append(f"{docs} lists {k[1]} for propagation model {k[0]}, which does not read it")
        elif doc[k] != code[k]:
            failures.append(f"{k[0]} {k[1]}: {docs} says unit/default {doc[k]}, the code {code[k]}")
    if not code:
        failures.append("rubble orbits models --tsv printed no key")
    return failures


def main():
    rubble, docs, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    doc = documented(docs)
    if doc is None:
        print(f"FAIL: {docs} has no ```toml block under '### Sweep configuration'")
        return 1
    failures, compared, resolved_keys = [], 0, set()
    for label, (config, given) in CONFIGS.items():
        cfg = os.path.join(work, f"{label}.toml")
        with open(cfg, "w", encoding="utf-8") as f:
            f.write(config)
        out = os.path.join(work, f"out_{label}")
        r = subprocess.run([rubble, "orbits", "sweep", cfg, "--out", out, "--fresh", "--threads", "1"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            print(r.stdout[-2000:], r.stderr[-2000:])
            print(f"FAIL: rubble orbits sweep on the minimal {label} configuration failed")
            return 1
        with open(os.path.join(out, "config.resolved.toml"), "rb") as f:
            resolved = tomllib.load(f)
        flat = {}
        for key, value in resolved.items():
            if isinstance(value, dict):
                for k, v in value.items():
                    flat[f"{key}.{k}"] = v
            else:
                flat[key] = value
        for name, value in flat.items():
            resolved_keys.add(name)
            if name not in doc:
                failures.append(f"{name}: resolved by the reader (value {value!r}) but not in the block of {docs}")
                continue
            text, comment = doc[name]
            if name in given or "example" in comment or "required" in comment:
                continue
            d = re.search(r"default:\s*(\[[^\]]*\]|\"[^\"]*\"|[^\s,;)]+)", comment)
            written = d.group(1) if d else text
            compared += 1
            if not same(si(tomllib.loads(f"v = {written}")["v"]), value):
                failures.append(f"{name} ({label} configuration): {docs} says {written}, the code uses {value!r}")
    for name in sorted(set(doc) - resolved_keys):
        failures.append(f"{name}: in the block of {docs}, but the reader does not read it")
    failures += check_models(rubble, docs)
    for f in failures:
        print("FAIL:", f)
    print(f"{len(doc)} documented keys, {compared} defaults compared; {len(failures)} mismatches")
    return 1 if failures or compared == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
