# SPDX-License-Identifier: GPL-3.0-or-later
"""The comparisons a validation workflow makes and its record for
docs/validation.md: the Python side of tests/support/validation_record.hpp.

    checks = Checks()
    checks.add("Q*_D at R = 1 m (J/kg)", 436.0, "Benz & Asphaug 1999 fit: 608", "304-1217", True)
    checks.add("a figure only reported", 0.5, "", "(reported)", None)
    folder = checks.write("disruption_threshold_8", "8 particles per radius")
    checks.finish(exit_on_failure=True)

and the workflows' shared steps: study_table(...) (a study run through
workflows/campaign.sh), write_csv(path, rows) and save_figure(fig, paths),
with plot_paths(plot, records, case).

A check's `ok` is True (pass), False (fail) or None (reported, not
asserted). write() puts $RUBBLE_VALIDATION_RECORDS/CASE.json (through a
temporary file) when that variable names a folder and a case is given, and
returns the folder (None otherwise), where workflows/validate.sh looks for
CASE.png too. finish() prints every failure and exits 1 on one when asked.
"""
import csv
import json
import os
import subprocess
import sys


class Checks:
    def __init__(self):
        self.checks, self.failed = [], []

    def add(self, quantity, measured, reference, bound, ok, message=None):
        """One comparison; `message` replaces the default failure line."""
        self.checks.append({"quantity": quantity, "measured": measured, "reference": reference, "bound": bound,
                            "pass": ok})
        if ok is False:
            shown = measured if isinstance(measured, str) else f"{measured:.4g}"
            self.failed.append(message or f"{quantity} = {shown}, bound {bound}" + (f" ({reference})" if reference
                                                                                     else ""))

    def write(self, case, resolution):
        records = os.environ.get("RUBBLE_VALIDATION_RECORDS") if case else None
        if records:
            path = os.path.join(records, case + ".json")
            with open(path + ".tmp", "w") as f:
                json.dump({"case": case, "resolution": resolution, "checks": self.checks}, f, indent=1)
            os.replace(path + ".tmp", path)
        return records

    def finish(self, exit_on_failure):
        for msg in self.failed:
            print("FAIL:", msg)
        if exit_on_failure and self.failed:
            sys.exit(1)


def plot_paths(plot, records, case):
    """Where a workflow's figure goes: --plot, and CASE.png in the records folder."""
    return [p for p in (plot, os.path.join(records, case + ".png") if records else None) if p]


def write_csv(path, rows):
    """One row per dict (the first's keys as the header), through a temporary file."""
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    os.replace(path + ".tmp", path)


def save_figure(fig, paths):
    fig.tight_layout()
    for p in paths:
        fig.savefig(p, dpi=120)


def study_table(script, study, out, rubble, run):
    """DIR/study.csv of a study (workflows/campaign.sh), run first when `run`
    is set (a rerun redoes only what changed or did not finish; the log is
    DIR/study.log); exits with a message naming `script` when the run fails
    or there is no table."""
    if run:
        root = os.path.dirname(os.path.abspath(__file__))
        cmd = [os.path.join(root, "campaign.sh"), study, "--out", out, "--", "--quiet", "all"]
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, "study.log"), "w") as log:
            r = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=dict(os.environ, RUBBLE=rubble))
        if r.returncode != 0:
            sys.exit(f"{script}: {' '.join(cmd)} failed (exit {r.returncode}); see {os.path.join(out, 'study.log')}")
    table = os.path.join(out, "study.csv")
    if not os.path.exists(table):
        sys.exit(f"{script}: {table} does not exist: run the study (--run) first")
    return table
