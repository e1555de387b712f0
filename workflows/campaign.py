#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Campaign and study files of rubble's workflows (docs/workflows.md).

A campaign (TOML) names a scene and each stage's options; a study names a
campaign and a grid of scene overrides. This module reads and checks both
before anything runs (unknown keys, wrong types, missing files are errors
that name the file and the key), and the Snakefile takes the checked
dictionaries from here.

  campaign.py check FILE.toml     check a campaign or a study, print what it runs
"""
import copy
import difflib
import itertools
import os
import re
import sys
import tomllib

# The campaign schema: section -> key -> (type, default). A type is a Python
# type or a tuple of allowed string values.
SCHEMA = {
    "campaign": {
        "name": (str, "campaign"),
        "scene": (str, None),           # required; relative to the campaign file
        "threads": (int, 0),            # 0: all cores
    },
    "hydro": {
        "set": (list, []),              # scene overrides, "key.path=value"
        "until": (str, ""),             # end time instead of the scene's
    },
    "handoff": {
        "linking_length": (str, "1.5h"),
        "damage_threshold": (float, 0.99),
        "bound": (bool, False),
        "bodies_per": (("fragment", "particle"), "fragment"),
        "target_radius": (str, ""),     # the ejecta boundary for beta, e.g. "3.75 m" (default: volume-equivalent)
        "surface_normal": (list, []),   # outward normal at the impact site for beta_n, [x, y, z] (default: against the impact)
    },
    "nbody": {
        "enabled": (bool, True),
        "duration": (str, "2h"),
        "set": (list, []),
    },
    "orbits": {
        "orbit": (("sampled", "given"), "sampled"),
        "population": (str, "pha"),     # sampled: neo, pha or a CSV element list
        "mode": (("marginal", "joint"), "joint"),
        "seed": (int, 1),
        "a_au": (float, 0.968),         # given
        "e": (float, 0.0242),
        "i_deg": (float, 7.309),
        "epoch": (str, "2030-01-03"),
        "lead_times": (list, ["5d", "15d", "30d"]),
        "model": (("two-body", "patched-conics", "numerical", "lvlh"), "patched-conics"),
        "cloud": (("catalogue", "statistics"), "catalogue"),  # the fragments themselves, or draws from the CDFs
        "source": (("nbody", "handoff"), "nbody"),  # which catalogue (nbody: reaccumulated, if nbody runs)
        "count": (int, 20000),          # statistics: fragments drawn
        "recentre": (bool, False),      # True: centre of mass on the nominal orbit (no push)
    },
    "sweep": {
        "enabled": (bool, True),
        "lead_time": (str, "15d"),
        "model": (("two-body", "patched-conics", "numerical", "lvlh"), "patched-conics"),
        "count": (int, 5000),           # statistics: fragments drawn (the cloud is [orbits] cloud/source)
        "azimuth_step_deg": (float, 30.0),
        "elevation_step_deg": (float, 30.0),
        "recentre": (bool, False),
        "ranks": (int, 1),              # MPI ranks for the sweep (mpirun -np)
    },
    "plots": {
        "cross_section_fields": (list, ["Damage", "Velocities", "Density", "Distention"]),
        "cross_section_states": (list, ["first", "middle", "last"]),
    },
}


class CampaignError(Exception):
    pass


def _suggest(word, candidates):
    m = difflib.get_close_matches(word, candidates, n=1)
    return f" (did you mean '{m[0]}'?)" if m else ""


def _check_type(where, key, value, kind):
    if isinstance(kind, tuple):
        if value not in kind:
            raise CampaignError(f"{where}: {key} = {value!r}: choose one of {', '.join(kind)}")
        return value
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if kind is list and isinstance(value, str):
        return [value]
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        raise CampaignError(f"{where}: {key} = {value!r} should be a {kind.__name__}")
    return value


def _read_toml(path):
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise CampaignError(f"{path}: no such file")
    except tomllib.TOMLDecodeError as e:
        raise CampaignError(f"{path}: not valid TOML: {e}")


def resolve(raw, path):
    """The campaign with defaults filled in, checked; paths made absolute."""
    out = {}
    for section, value in raw.items():
        if section not in SCHEMA:
            raise CampaignError(f"{path}: unknown section [{section}]{_suggest(section, list(SCHEMA))}; "
                                f"sections are {', '.join(SCHEMA)}")
        if not isinstance(value, dict):
            raise CampaignError(f"{path}: {section} must be a table [{section}]")
    for section, keys in SCHEMA.items():
        given = dict(raw.get(section, {}))
        res = {}
        for key, (kind, default) in keys.items():
            if key in given:
                res[key] = _check_type(f"{path}: [{section}]", key, given.pop(key), kind)
            elif default is None:
                raise CampaignError(f"{path}: [{section}] needs '{key}'")
            else:
                res[key] = copy.deepcopy(default)
        for key in given:
            raise CampaignError(f"{path}: [{section}] has no key '{key}'{_suggest(key, list(keys))}")
        out[section] = res
    base = os.path.dirname(os.path.abspath(path))
    scene = out["campaign"]["scene"]
    scene = scene if os.path.isabs(scene) else os.path.normpath(os.path.join(base, scene))
    if not os.path.isfile(scene):
        raise CampaignError(f"{path}: [campaign] scene = {out['campaign']['scene']!r}: no such file ({scene})")
    out["campaign"]["scene"] = scene
    pop = out["orbits"]["population"]
    if out["orbits"]["orbit"] == "sampled" and pop not in ("neo", "pha"):
        p = pop if os.path.isabs(pop) else os.path.normpath(os.path.join(base, pop))
        if not os.path.isfile(p):
            raise CampaignError(f"{path}: [orbits] population = {pop!r}: neither neo, pha nor a file")
        out["orbits"]["population"] = p
    for s in out["hydro"]["set"] + out["nbody"]["set"]:
        if not isinstance(s, str) or "=" not in s:
            raise CampaignError(f"{path}: overrides are 'key.path=value' strings, not {s!r}")
    if not out["orbits"]["lead_times"]:
        raise CampaignError(f"{path}: [orbits] lead_times is empty")
    for t in out["orbits"]["lead_times"] + [out["sweep"]["lead_time"]]:
        if not re.fullmatch(r"\s*[0-9.eE+-]+\s*[a-z]*\s*", str(t)):
            raise CampaignError(f"{path}: lead time {t!r} is not a duration such as '15d'")
    for key in ("count",):
        if out["orbits"][key] < 1 or out["sweep"][key] < 1:
            raise CampaignError(f"{path}: [orbits]/[sweep] count must be at least 1")
    if out["sweep"]["ranks"] < 1:
        raise CampaignError(f"{path}: [sweep] ranks must be at least 1")
    normal = out["handoff"]["surface_normal"]
    if normal and (len(normal) != 3 or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in normal)
                   or not any(normal)):
        raise CampaignError(f"{path}: [handoff] surface_normal = {normal!r}: give three numbers [x, y, z], not all zero")
    return out


def load_campaign(path):
    return resolve(_read_toml(path), path)


def load_study(path):
    """A study: [study] campaign = FILE, name; [grid] KEY = [values], where
    KEY is a scene key ("materials.target.porosity.porosity", appended to
    hydro.set), "nbody:key.path" (appended to nbody.set) or
    "campaign:section.key" (a campaign value, e.g. "campaign:orbits.model").
    Returns the name, {run_id: campaign} and the grid as {run_id: {key: value}}."""
    raw = _read_toml(path)
    for section in raw:
        if section not in ("study", "grid"):
            raise CampaignError(f"{path}: unknown section [{section}]; a study has [study] and [grid]")
    st = raw.get("study", {})
    for key in st:
        if key not in ("campaign", "name"):
            raise CampaignError(f"{path}: [study] has no key '{key}'{_suggest(key, ['campaign', 'name'])}")
    if "campaign" not in st:
        raise CampaignError(f"{path}: [study] needs 'campaign' (the campaign file each run starts from)")
    base = os.path.dirname(os.path.abspath(path))
    cpath = st["campaign"] if os.path.isabs(st["campaign"]) else os.path.join(base, st["campaign"])
    campaign = load_campaign(cpath)
    grid = raw.get("grid", {})
    if not grid:
        raise CampaignError(f"{path}: [grid] is empty; give scene keys with lists of values")
    keys = list(grid)
    for k in keys:
        if not isinstance(grid[k], list) or not grid[k]:
            raise CampaignError(f"{path}: [grid] {k} must be a non-empty list of values")
    for k in keys:
        if k.startswith("campaign:"):
            sec, _, key = k[len("campaign:"):].partition(".")
            if sec not in SCHEMA or key not in SCHEMA[sec]:
                raise CampaignError(f"{path}: [grid] {k}: no campaign key {sec}.{key}")
    runs, values = {}, {}
    for n, combo in enumerate(itertools.product(*(grid[k] for k in keys))):
        rid = f"run_{n:03d}"
        raw_c = copy.deepcopy(campaign)
        for k, v in zip(keys, combo):
            if k.startswith("campaign:"):  # a campaign key, e.g. campaign:orbits.model
                sec, _, key = k[len("campaign:"):].partition(".")
                raw_c[sec][key] = v
            elif k.startswith("nbody:"):   # an N-body configuration override
                raw_c["nbody"]["set"].append(f"{k[len('nbody:'):]}={toml_value(v)}")
            else:                          # a scene key (hydro --set)
                raw_c["hydro"]["set"].append(f"{k}={toml_value(v)}")
        raw_c["campaign"]["name"] = f"{st.get('name', 'study')}/{rid}"
        # Check the changed campaign again (types, choices).
        runs[rid] = resolve(raw_c, cpath)
        values[rid] = dict(zip(keys, combo))
    return st.get("name", "study"), runs, values


def toml_value(v):
    """A value as the `--set` option reads it (TOML)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace('"', '\\"') + '"'
    return repr(v)


def dump_toml(d, prefix=""):
    """A small TOML writer for the resolved campaign (tables of scalars and lists)."""
    lines = []
    scalars = {k: v for k, v in d.items() if not isinstance(v, dict)}
    if prefix and scalars:
        lines.append(f"[{prefix}]")
    for k, v in scalars.items():
        if isinstance(v, list):
            lines.append(f"{k} = [{', '.join(toml_value(x) for x in v)}]")
        else:
            lines.append(f"{k} = {toml_value(v)}")
    for k, v in d.items():
        if isinstance(v, dict):
            lines.append("")
            lines.append(dump_toml(v, f"{prefix}.{k}" if prefix else k))
    return "\n".join(lines)


def main(argv):
    if len(argv) != 3 or argv[1] != "check":
        print(__doc__, file=sys.stderr)
        return 2
    path = argv[2]
    try:
        raw = _read_toml(path)
        if "study" in raw or "grid" in raw:
            name, runs, values = load_study(path)
            print(f"{path}: study '{name}', {len(runs)} runs")
            for rid, v in values.items():
                print(f"  {rid}: " + ", ".join(f"{k} = {x}" for k, x in v.items()))
        else:
            c = load_campaign(path)
            print(f"{path}: campaign '{c['campaign']['name']}' on {c['campaign']['scene']}")
            print(dump_toml(c))
    except CampaignError as e:
        print(f"campaign: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
