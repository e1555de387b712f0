#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes docs/validation.md from the validation suite's results.

    validation_report.py CASES.toml RECORDS_DIR JUNIT.xml OUT.md [--quick] [--command TEXT]

CASES.toml is workflows/validation_cases.toml; RECORDS_DIR holds one CASE.json
per case that ran (tests/support/validation_record.hpp writes them); JUNIT.xml
is CTest's --output-junit file of the same run (each test's status and time).
The page lists, per case, the reference, each compared quantity with its
measured value, bound and result, the resolution and the wall time, and
shows the plot a case left as RECORDS_DIR/CASE.png (copied to
validation/CASE.png beside OUT.md). Each case's CTest results are kept as
RECORDS_DIR/CASE.result.json, so that a case that did not run in this
invocation (validate.sh --case) is shown with its last results, dated; the
cases that did not run in this invocation (--quick) and those not built yet
are listed as such. Exit status 0 (the pass/fail is CTest's).
"""
import argparse
import datetime
import json
import os
import platform
import shutil
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET


def junit_results(path):
    """{test name: (status, seconds)} from CTest's JUnit file."""
    out = {}
    if not os.path.exists(path):
        return out
    for case in ET.parse(path).getroot().iter("testcase"):
        status = case.get("status", "")
        if case.find("failure") is not None or status == "fail":
            status = "fail"
        elif case.find("skipped") is not None or status in ("notrun", "disabled"):
            status = "not run"
        else:
            status = "pass"
        out[case.get("name")] = (status, float(case.get("time", "0") or 0))
    return out


def git_describe(root):
    try:
        return subprocess.run(["git", "-C", root, "describe", "--always", "--dirty"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cases")
    ap.add_argument("records")
    ap.add_argument("junit")
    ap.add_argument("out")
    ap.add_argument("--quick", action="store_true", help="the run was the reduced set")
    ap.add_argument("--command", default="./workflows/validate.sh", help="the command that ran the suite")
    a = ap.parse_args()
    with open(a.cases, "rb") as f:
        cases = tomllib.load(f)["cases"]
    runs = junit_results(a.junit)
    root = os.path.dirname(os.path.dirname(os.path.abspath(a.cases)))

    rows, notes, figures, not_run, not_built = [], [], [], [], []
    today = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    passed = failed = 0
    for key, c in cases.items():
        if c.get("status") == "not built":
            not_built.append(f"- **{c['title']}** ({c['reference']}): {' '.join(c['missing'].split())}")
            continue
        results = [runs.get(t) for t in c["tests"]]
        stored = os.path.join(a.records, key + ".result.json")
        ran_now = all(r is not None and r[0] != "not run" for r in results)
        earlier = ""
        if ran_now:  # kept, so that a later run of other cases (validate.sh --case) still shows this one
            with open(stored + ".tmp", "w") as f:
                json.dump({"results": results, "date": today}, f)
            os.replace(stored + ".tmp", stored)
        elif os.path.exists(stored):
            kept = json.load(open(stored))
            results, earlier = [tuple(r) for r in kept["results"]], f" (run {kept['date']})"
        if any(r is None or r[0] == "not run" for r in results):
            not_run.append(f"- **{c['title']}** (`{'`, `'.join(c['tests'])}`)"
                           + (": in the full set only" if a.quick and not c.get("quick") else ""))
            continue
        ok = all(r[0] == "pass" for r in results)
        passed += ok
        failed += not ok
        rec_path = os.path.join(a.records, key + ".json")
        record = json.load(open(rec_path)) if os.path.exists(rec_path) else None
        wall = sum(r[1] for r in results)
        if not record or not record["checks"]:
            rows.append(f"| {c['title']} | {c['reference']} | (no record) | | | {'pass' if ok else 'FAIL'} | | "
                        f"{wall:.1f} s{earlier} |")
        else:
            for k, chk in enumerate(record["checks"]):
                first = k == 0
                rows.append("| {} | {} | {} | {} | {} | {} | {} | {} |".format(
                    c["title"] if first else "", c["reference"] if first else "", chk["quantity"],
                    "—" if chk["measured"] is None else chk["measured"] if isinstance(chk["measured"], str)
                    else f"{chk['measured']:.6g}",
                    f"{chk['reference']} {chk['bound']}".strip(),
                    "reported, not asserted" if chk["pass"] is None else "pass" if chk["pass"] else "FAIL",
                    record["resolution"] if first else "", f"{wall:.1f} s{earlier}" if first else ""))
        notes.append(f"- **{c['title']}**: {' '.join(c['setup'].split())}")
        figure = os.path.join(a.records, key + ".png")
        if os.path.exists(figure):  # a case's plot, copied beside the page
            folder = os.path.join(os.path.dirname(os.path.abspath(a.out)), "validation")
            os.makedirs(folder, exist_ok=True)
            shutil.copyfile(figure, os.path.join(folder, key + ".png"))
            figures.append(f"![{c['title']}](validation/{key}.png)")

    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    lines = [
        "# Validation",
        "",
        "<!-- Generated by workflows/validation_report.py from workflows/validation_cases.toml;"
        " do not edit by hand: run ./workflows/validate.sh -->",
        "",
        f"Generated {now} by `{a.command}` at rubble {git_describe(root)} on {platform.node()} "
        f"({os.cpu_count()} cores){', the reduced set (--quick)' if a.quick else ''}: "
        f"{passed} case(s) passed, {failed} failed, {len(not_run)} not run here, {len(not_built)} not built yet. "
        "Every comparison marked pass or FAIL is asserted by its test; those marked \"reported, not asserted\" are "
        "measured against a reference whose set-up differs or a target not yet reached (each case's notes say which); "
        "the references are in [references.md](references.md).",
        "",
        "| case | reference | quantity | measured | bound | result | resolution | wall time |",
        "|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        "## Where the set-ups differ from the references",
        "",
        *notes,
        "",
    ]
    if figures:
        lines += ["## Figures", "", *[f + "\n" for f in figures]]
    if not_run:
        lines += ["## Not run in this invocation", "", *not_run, ""]
    if not_built:
        lines += ["## Not built yet", "",
                  "These comparisons are part of the suite's plan and have no test yet; no result is claimed for them.",
                  "", *not_built, ""]
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, a.out)
    print(f"wrote {a.out}: {passed} passed, {failed} failed, {len(not_run)} not run, {len(not_built)} not built")
    return 0


if __name__ == "__main__":
    sys.exit(main())
