#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The report of one campaign run (docs/workflows.md): the key numbers
(summary.json), a Markdown page and an HTML page with the figures, the key
numbers, the resolution each stage ran at with the error the project's
accuracy studies measured there (docs/figures/*.csv), and the resolved
configuration.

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


def validation_rows():
    """Per stage, the validation suite's cases that check its answers
    (workflows/validation_cases.toml): those with a test, and those the
    plan has that are not built yet."""
    here = os.path.dirname(os.path.abspath(__file__))
    cases = tomllib.load(open(os.path.join(here, "validation_cases.toml"), "rb"))["cases"]
    page = os.path.join(os.path.dirname(here), "docs", "validation.md")
    rows = []
    for stage in ("hydro", "handoff", "nbody", "orbits"):
        built = [c["title"] for c in cases.values() if c.get("stage") == stage and c.get("status") != "not built"]
        plan = [c["title"] for c in cases.values() if c.get("stage") == stage and c.get("status") == "not built"]
        text = ("cases with a test (docs/validation.md gives what each asserts and what it misses): "
                + "; ".join(built) if built else "no validation case checks it yet")
        if plan:
            text += ". Not built yet, so not validated: " + "; ".join(plan)
        rows.append((stage, text))
    return rows, page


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


FIGURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "figures")


def study(name):
    """The rows of one accuracy study shipped in docs/figures (empty if absent)."""
    path = os.path.join(FIGURES, name)
    return list(csv.DictReader(open(path))) if os.path.exists(path) else []


def loglog(rows, x, xkey, ykey):
    """y at x, interpolated in log-log between the study's rows; None outside them."""
    pts = sorted((float(r[xkey]), float(r[ykey])) for r in rows)
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if x0 <= x <= x1 and x1 > x0 and y0 > 0 and y1 > 0:
            w = (np.log(x) - np.log(x0)) / (np.log(x1) - np.log(x0))
            return float(np.exp((1 - w) * np.log(y0) + w * np.log(y1)))
    return None


def resolution(run, cfg):
    """Each stage's resolution and the error measured at it by the accuracy
    studies (rows of (quantity, value)) and the same as a dict."""
    rows, d = [], {}
    sc = tomllib.load(open(os.path.join(run, "hydro", "scene.resolved.toml"), "rb"))
    last = open(os.path.join(run, "hydro", "last_state.txt")).read().strip()
    if not os.path.isabs(last):
        last = os.path.join(run, "hydro", last)
    with h5py.File(last, "r") as f:
        d["hydro_particles"] = int(f["PartType0"]["Masses"].shape[0])
    num = sc.get("numerics", {})
    eta = float(num.get("eta", 1.3))
    d["hydro_eta"], d["hydro_kernel"] = eta, num.get("kernel", "")
    rows.append(("hydro", f"{d['hydro_particles']} particles, kernel {d['hydro_kernel']}, eta {eta:g}, Courant "
                 f"{float(num.get('courant', 0.3)):g}, time bins {int(num.get('time_bins', 0))}"))
    cyl = [r for r in study("spinning_cylinder_accuracy.csv") if abs(float(r["eta"]) - eta) < 1e-9]
    for name, b in sc.get("bodies", {}).items():
        if "radius" not in b or float(b.get("spacing", 0)) <= 0:
            continue
        per = float(b["radius"]) / float(b["spacing"])
        d[f"hydro_{name}_particles_per_radius"] = per
        err = loglog(cyl, per, "resolution", "error")
        if err is not None:
            d[f"hydro_{name}_cylinder_stress_error"] = err
            what = f"{100 * err:.2g} % (spinning elastic cylinder at {per:.3g} particles per radius)"
        elif cyl:
            lo = min(cyl, key=lambda r: float(r["resolution"]))
            what = (f"not measured: outside the verified {min(float(r['resolution']) for r in cyl):g}-"
                    f"{max(float(r['resolution']) for r in cyl):g} particles per radius "
                    f"({100 * float(lo['error']):.2g} % at the coarsest)")
        else:
            what = "not measured at this eta"
        rows.append((f"hydro: {name}, radius {float(b['radius']):g} m, spacing {float(b['spacing']):g} m",
                     f"{per:.3g} particles per radius; stress error {what}"))
    rows.append(("hydro: beta, fragment statistics", "not yet shown to converge with resolution"))
    nb = os.path.join(run, "nbody", "config.resolved.toml")
    if cfg["nbody"]["enabled"] and os.path.exists(nb):
        g = tomllib.load(open(nb, "rb")).get("gravity", {})
        if g.get("method") == "tree":
            theta, order = float(g["theta"]), 2 if g.get("multipole") == "quadrupole" else 0
            tree = [r for r in study("nbody_accuracy.csv") if r["method"] == "tree" and int(r["order"]) == order
                    and r["steps_per_crossing"] == "25"]
            err = loglog(tree, theta, "theta", "median_force_error")
            d["nbody_theta"] = theta
            if err is not None:
                d["nbody_median_force_error"] = err
            rows.append(("nbody", f"tree, theta {theta:g}, {g.get('multipole')}: median force error "
                         + (f"{err:.2g} (Plummer sphere)" if err is not None else "not measured at this theta")))
        else:
            rows.append(("nbody", f"gravity {g.get('method')}"))
    model = cfg["orbits"]["model"]
    orb = [r for r in study("orbits_accuracy.csv") if r["model"] == model]
    if model in ("numerical", "lvlh"):  # a campaign integrates with the module's defaults
        orb = [r for r in orb if r["stepper"] == "dopri5" and float(r["tolerance"]) == 1e-10]
    else:
        orb = orb[-1:]  # its approach tolerance does not move the figures
    if orb:
        r = orb[0]
        d["orbits_fraction_error"] = float(r["fraction_error"])
        d["orbits_median_distance_error"] = float(r["median_distance_error"])
        rows.append(("orbits", f"{model}: impacting mass fraction off by {float(r['fraction_error']):.2g} and "
                     f"closest approaches by a median {float(r['median_distance_error']):.2g} (relative) against "
                     "the full Sun + Earth model (15-day lead, the study's sample orbit)"))
    else:
        rows.append(("orbits", f"{model}: not in the accuracy study"))
    return rows, d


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
    res_rows, s["resolution"] = resolution(run, cfg)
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
    md += ["", "## Resolution and expected error", "",
           "Each stage's resolution, and the error the project's accuracy studies measured there "
           "(docs/performance.md).", "", "| stage | resolution and error |", "|---|---|"]
    md += [f"| {k} | {v} |" for k, v in res_rows]
    val_rows, val_page = validation_rows()
    md += ["", "## Validation", "",
           f"What the validation suite compares each stage's answers with ({val_page}; "
           "./workflows/validate.sh). This campaign's numbers are validated only as far as these cases "
           "reach: beta and the fragment statistics are not.", "", "| stage | validation cases |", "|---|---|"]
    md += [f"| {k} | {v} |" for k, v in val_rows]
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
    h += ["</table>", "<h2>Resolution and expected error</h2>",
          "<table><tr><th>stage</th><th>resolution and error</th></tr>"]
    h += [f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in res_rows]
    h += ["</table>", "<h2>Validation</h2>",
          f"<p>What the validation suite compares each stage's answers with (<a href='{html.escape(val_page)}'>"
          f"{html.escape(val_page)}</a>; ./workflows/validate.sh). This campaign's numbers are validated only as far "
          "as these cases reach: beta and the fragment statistics are not.</p>",
          "<table><tr><th>stage</th><th>validation cases</th></tr>"]
    h += [f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in val_rows]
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
