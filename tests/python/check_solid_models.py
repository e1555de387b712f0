#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""docs/scenes.md against the registered EOS and solid models.

`rubble hydro models --tsv` prints every equation of state and every
registered strength, fracture and porosity model with its scene keys, units
and defaults (from the model's own parameter list, whose defaults are its
struct's initialisers). This checks that docs/scenes.md documents exactly
those models, the EOS under "## [materials.NAME]" / "#### eos = \"<name>\"",
the others under "### [materials.NAME.<table>]" / "#### model = \"<name>\"", with a key
table whose keys are the model's, in any order, and whose defaults agree:
numbers (with their units converted to SI), flags, "required" and the words
of derived defaults.
Usage: check_solid_models.py RUBBLE DOCS_SCENES_MD
"""
import re
import subprocess
import sys

UNITS = {"": 1.0, "Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9, "m/s": 1.0, "kg/m^3": 1.0, "kg/m³": 1.0,
         "m^-3": 1.0, "rad": 1.0}


def registry(rubble):
    out = subprocess.run([rubble, "hydro", "models", "--tsv"], check=True, capture_output=True, text=True).stdout
    models = {}
    for line in out.splitlines():
        table, model, key, unit, fallback = line.split("\t")
        keys = models.setdefault((table, model), {})
        if key:
            keys[key] = fallback
    return models


def documented(path):
    models, table, current = {}, None, None
    for line in open(path, encoding="utf-8"):
        if line.startswith("## [materials.NAME]"):
            table, current = "eos", None
            continue
        m = re.match(r'^#### eos = "([a-z_]+)"', line)
        if m and table == "eos":
            current = ("eos", m.group(1))
            models[current] = {}
            continue
        m = re.match(r"^### \[materials\.NAME\.([a-z]+)\]", line)
        if m:
            table, current = m.group(1), None
            continue
        m = re.match(r'^#### model = "([a-z_]+)"', line)
        if m and table:
            current = (table, m.group(1))
            models[current] = {}
            continue
        if line.startswith("#"):
            table, current = None, None
            continue
        if current and line.startswith("| `"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            models[current][cells[0].strip("`")] = cells[1]
    return models


def same_default(code, doc):
    if code == doc:
        return True
    try:
        value = float(code)
    except ValueError:
        return False
    m = re.match(r"^([-+0-9.eE]+)\s*(\S*)$", doc)
    if not m or m.group(2) not in UNITS:
        return False
    written = float(m.group(1)) * UNITS[m.group(2)]
    return abs(written - value) <= 1e-12 * max(abs(value), 1e-300)


def main():
    rubble, docs = sys.argv[1], sys.argv[2]
    code, doc = registry(rubble), documented(docs)
    failures = []
    for model in sorted(set(code) | set(doc)):
        label = ('[materials.NAME] eos = "%s"' % model[1] if model[0] == "eos"
                 else "[materials.NAME.%s] model = \"%s\"" % model)
        if model not in doc:
            failures.append("%s: registered, but %s has no '#### model = \"%s\"' section under it" % (label, docs, model[1]))
            continue
        if model not in code:
            failures.append("%s: documented in %s, but no such model is registered" % (label, docs))
            continue
        for key in sorted(set(code[model]) | set(doc[model])):
            if key not in doc[model]:
                failures.append("%s: key '%s' (default %s) is not in the docs table" % (label, key, code[model][key]))
            elif key not in code[model]:
                failures.append("%s: the docs list key '%s', which the model does not read" % (label, key))
            elif not same_default(code[model][key], doc[model][key]):
                failures.append("%s: key '%s' defaults to '%s' in the code, '%s' in the docs"
                                % (label, key, code[model][key], doc[model][key]))
    for f in failures:
        print("FAIL:", f)
    n_keys = sum(len(k) for k in code.values())
    print("%d models, %d keys compared; %d mismatches" % (len(code), n_keys, len(failures)))
    return 1 if failures or not code else 0


if __name__ == "__main__":
    sys.exit(main())
