#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The report of one campaign run (docs/workflows.md): the key numbers
(summary.json), a Markdown page and an HTML page with the figures, the key
numbers and the resolved configuration.

Usage: report.py RUN_DIR"""
import csv
import html
import tomllib
import json
import os
import sys

import h5py
import numpy as np


def fragments(path):
    with h5py.File(path, "r") as f:
        m = f["Fragments"]["Masses"][:]
        mt = dict(f["MomentumTransfer"].attrs) if "MomentumTransfer" in f else {}
    return m, mt


def atomic_write(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def configured(run):
    """What this run's campaign asks for (stale files of earlier
    configurations in the folder are not reported)."""
    c = tomllib.load(open(os.path.join(run, "campaign.resolved.toml"), "rb"))
    leads = [os.path.join(run, "orbits", f"lead_{str(t).replace(' ', '')}", "summary.csv")
             for t in c["orbits"]["lead_times"]]
    return c, leads


def main(run):
    s = {}
    cfg, lead_files = configured(run)
    m, mt = fragments(os.path.join(run, "handoff", "fragments.h5"))
    s["fragments"] = int(len(m))
    s["largest_remnant_fraction"] = float(m.max() / m.sum())
    s["beta"] = float(mt.get("Beta", float("nan")))
    s["beta_normal"] = float(mt.get("BetaNormal", float("nan")))
    s["target_delta_v_m_s"] = float(mt.get("TargetDeltaV", float("nan")))
    nb = os.path.join(run, "nbody", "fragments.h5")
    if cfg["nbody"]["enabled"] and os.path.exists(nb):
        mn, _ = fragments(nb)
        s["reaccumulated_fragments"] = int(len(mn))
        s["reaccumulated_largest_fraction"] = float(mn.max() / mn.sum())
    orbit = json.load(open(os.path.join(run, "orbits", "orbit.json")))
    s["orbit"] = orbit["sample"] | {"branch": orbit["solutions"][0]["branch"], "node": orbit["solutions"][0]["node"]}
    leads = []
    for fcsv in lead_files:
        for r in csv.DictReader(open(fcsv)):
            leads.append({k: (float(v) if k not in ("model",) else v) for k, v in r.items()})
    leads.sort(key=lambda r: r["lead_time_d"])
    s["dispersion"] = leads
    if leads:
        s["impacting_mass_fraction"] = leads[len(leads) // 2]["impacting_mass_fraction"]
        s["impacting_mass_fraction_lead_time_d"] = leads[len(leads) // 2]["lead_time_d"]
    sw = os.path.join(run, "orbits", "sweep", "sweep.csv")
    if cfg["sweep"]["enabled"] and os.path.exists(sw):
        r = next(csv.DictReader(open(sw)))
        s["best_asymptote_fraction"] = float(r["best_fraction"])
        s["best_asymptote_deg"] = [float(r["best_azimuth_deg"]), float(r["best_elevation_deg"])]
        s["worst_asymptote_fraction"] = float(r["worst_fraction"])
        s["worst_asymptote_deg"] = [float(r["worst_azimuth_deg"]), float(r["worst_elevation_deg"])]
        s["sweep_lead_time_d"] = float(r["lead_time_d"])
    atomic_write(os.path.join(run, "summary.json"), json.dumps(s, indent=1) + "\n")

    resolved = open(os.path.join(run, "campaign.resolved.toml")).read()
    o = s["orbit"]
    rows = [("fragments after the fragmentation phase", f"{s['fragments']}"),
            ("largest remnant (mass fraction), handoff", f"{s['largest_remnant_fraction']:.4f}"),
            ("beta (along the impact direction / surface normal)", f"{s['beta']:.3f} / {s['beta_normal']:.3f}"),
            ("target Delta-v", f"{s['target_delta_v_m_s']:.4g} m/s")]
    if "reaccumulated_fragments" in s:
        rows += [("bodies after reaccumulation", f"{s['reaccumulated_fragments']}"),
                 ("largest remnant after reaccumulation", f"{s['reaccumulated_largest_fraction']:.4f}")]
    rows.append(("impacting orbit", f"a = {o['a_au']:.4f} au, e = {o['e']:.4f}, i = {o['i_deg']:.3f} deg "
                 f"({o['orbit']}), impact {o['epoch']}, {o['branch']} {o['node']}"))
    for r in leads:
        rows.append((f"impacting mass (number) fraction, lead {r['lead_time_d']:g} d, {r['model']}",
                     f"{r['impacting_mass_fraction']:.4g} ({r['impacting_number_fraction']:.4g})"))
    if "best_asymptote_fraction" in s:
        rows.append((f"best approach asymptote, lead {s['sweep_lead_time_d']:g} d",
                     f"{s['best_asymptote_fraction']:.4g} at azimuth {s['best_asymptote_deg'][0]:.1f}, "
                     f"elevation {s['best_asymptote_deg'][1]:.1f} deg"))
        rows.append(("worst approach asymptote", f"{s['worst_asymptote_fraction']:.4g} at "
                     f"({s['worst_asymptote_deg'][0]:.1f}, {s['worst_asymptote_deg'][1]:.1f}) deg"))
    captions = [("cross_sections.png", "Cross-sections on the plane through the centre of mass"),
                ("size_frequency.png", "Fragment size-frequency distribution"),
                ("speeds.png", "Fragment speeds relative to the centre of mass"),
                ("beta_lorenz.png", "Momentum transfer: Lorenz curve and momentum by speed"),
                ("reaccumulation.png", "Reaccumulation history"),
                ("impacting_vs_lead_time.png", "Impacting fraction against lead time"),
                ("cost_map.png", "Impacting mass over the approach asymptotes")]
    drawn = set(open(os.path.join(run, "figures", "drawn.txt")).read().split())
    figs = [(f, c) for f, c in captions if f in drawn]
    missing = [c for f, c in captions if f not in drawn]
    name = os.path.basename(os.path.abspath(run))
    md = [f"# rubble campaign report: {name}", "", "## Key numbers", "", "| quantity | value |", "|---|---|"]
    md += [f"| {k} | {v} |" for k, v in rows]
    md += ["", "## Figures", ""]
    for f, c in figs:
        md += [f"### {c}", "", f"![{c}](figures/{f})", ""]
    if missing:
        md += ["Not drawn (the stage did not run): " + "; ".join(missing), ""]
    md += ["## Resolved configuration", "", "```toml", resolved.rstrip(), "```", ""]
    atomic_write(os.path.join(run, "report.md"), "\n".join(md))
    h = ["<!DOCTYPE html>", "<html><head><meta charset='utf-8'>",
         f"<title>rubble campaign report: {html.escape(name)}</title>",
         "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}"
         "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px}"
         "img{max-width:100%}pre{background:#f6f6f6;padding:8px}</style></head><body>",
         f"<h1>rubble campaign report: {html.escape(name)}</h1>", "<h2>Key numbers</h2>",
         "<table><tr><th>quantity</th><th>value</th></tr>"]
    h += [f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in rows]
    h += ["</table>", "<h2>Figures</h2>"]
    for f, c in figs:
        h += [f"<h3>{html.escape(c)}</h3>", f"<img src='figures/{f}' alt='{html.escape(c)}'>"]
    if missing:
        h += ["<p>Not drawn (the stage did not run): " + html.escape("; ".join(missing)) + "</p>"]
    h += ["<h2>Resolved configuration</h2>", f"<pre>{html.escape(resolved)}</pre>", "</body></html>", ""]
    atomic_write(os.path.join(run, "report.html"), "\n".join(h))
    print(os.path.join(run, "report.html"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
