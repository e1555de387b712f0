#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# campaign_report.sh ROOT RUBBLE WORKDIR: the tiny campaign runs end to end on
# Snakemake and renders its report with every figure (non-empty); a rerun does
# nothing; a changed orbit option reruns only the orbit stages; a bad campaign
# is refused before anything runs; a two-run study gathers one table.
set -euo pipefail
root=$1; rubble=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
export RUBBLE=$rubble
run() { "$root/workflows/campaign.sh" "$@"; }
run "$root/tests/campaign/tiny.toml" --out "$work/tiny" > "$work/tiny.log" 2>&1 || { tail -40 "$work/tiny.log"; exit 1; }
for f in cross_sections size_frequency speeds beta_lorenz reaccumulation impacting_vs_lead_time cost_map; do
  [ -s "$work/tiny/figures/$f.png" ] || { echo "missing or empty figure: $f.png"; exit 1; }
  grep -q "figures/$f.png" "$work/tiny/report.html" || { echo "report.html does not show $f.png"; exit 1; }
  grep -q "figures/$f.png" "$work/tiny/report.md" || { echo "report.md does not show $f.png"; exit 1; }
done
/usr/bin/python3 - "$work/tiny/summary.json" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
for k in ("fragments", "largest_remnant_fraction", "beta", "impacting_mass_fraction", "best_asymptote_fraction",
          "reaccumulated_largest_fraction"):
    assert k in s and not (isinstance(s[k], float) and math.isnan(s[k])), f"summary.json: {k} missing or NaN"
assert 0 < s["largest_remnant_fraction"] <= 1 and 0 <= s["impacting_mass_fraction"] <= 1
assert len(s["dispersion"]) == 2
# The resolution section: the tiny scene's 3 m target at 0.6 m (5 per
# radius, the spinning cylinder's 7.4 % at eta 1.5), the tree at theta 0.5
# with quadrupoles, patched conics (docs/figures' studies).
r = s["resolution"]
assert r["hydro_particles"] > 0, r
assert abs(r["hydro_target_particles_per_radius"] - 5.0) < 1e-9, r
assert abs(r["hydro_target_cylinder_stress_error"] - 0.0741114) < 1e-9, r
assert "hydro_impactor_cylinder_stress_error" not in r, "1 particle per radius is outside the study"
assert abs(r["nbody_median_force_error"] - 1.299e-4) < 1e-9, r
assert abs(r["orbits_fraction_error"] - 0.00262666) < 1e-9, r
PY
grep -q "^## Resolution and expected error" "$work/tiny/report.md" || { echo "report.md has no resolution section"; exit 1; }
grep -q "^## Validation" "$work/tiny/report.md" || { echo "report.md has no validation section"; exit 1; }
grep -q "| handoff | cases with a test .*: Momentum transfer of the four target structures; Dust-aggregate collision outcomes.*Not built yet" \
  "$work/tiny/report.md" || { echo "report.md's validation section should list the handoff's cases"; exit 1; }
grep -q "beta and the fragment statistics are not" "$work/tiny/report.md" \
  || { echo "report.md should say that beta is not validated"; exit 1; }
grep -q "not yet shown to converge with resolution" "$work/tiny/report.md" || { echo "report.md does not say beta's convergence is open"; exit 1; }
# Nothing changed: nothing runs.
run "$root/tests/campaign/tiny.toml" --out "$work/tiny" > "$work/again.log" 2>&1
grep -q "Nothing to be done" "$work/again.log" || { echo "a rerun without changes ran jobs"; tail -20 "$work/again.log"; exit 1; }
# Another lead time: the orbit stages rerun, hydro, handoff and nbody do not.
sed -e 's/lead_times = \["5d", "15d"\]/lead_times = ["5d", "10d"]/' \
    -e "s|scene = \"tiny_scene.toml\"|scene = \"$root/tests/campaign/tiny_scene.toml\"|" \
    "$root/tests/campaign/tiny.toml" > "$work/tiny_changed.toml"
state_before=$(stat -c %Y "$work/tiny/hydro/last_state.txt")
run "$work/tiny_changed.toml" --out "$work/tiny" > "$work/changed.log" 2>&1 || { tail -30 "$work/changed.log"; exit 1; }
for rule in hydro handoff nbody; do
  if grep -q "^rule $rule:" "$work/changed.log"; then echo "changing a lead time reran $rule"; exit 1; fi
done
grep -q "^rule disperse:" "$work/changed.log" || { echo "changing a lead time did not rerun disperse"; exit 1; }
[ "$(stat -c %Y "$work/tiny/hydro/last_state.txt")" = "$state_before" ] || { echo "hydro output was rewritten"; exit 1; }
[ -s "$work/tiny/orbits/lead_10d/summary.csv" ] || { echo "no summary for the new lead time"; exit 1; }
# Interrupted in the hydro stage (its completion marker and everything after
# it not yet written, the states so far on disk): the rerun continues from
# the last state.
rm -r "$work/tiny/hydro/last_state.txt" "$work/tiny/hydro/finished" "$work/tiny/handoff" "$work/tiny/nbody" "$work/tiny/orbits" \
      "$work/tiny/figures" "$work/tiny/report.html" "$work/tiny/report.md" "$work/tiny/summary.json"
last=$(ls "$work/tiny/hydro"/state_*.h5 | sort | tail -1)
run "$work/tiny_changed.toml" --out "$work/tiny" > "$work/resume.log" 2>&1 || { tail -30 "$work/resume.log"; exit 1; }
grep -q "restart from .*$(basename "$last")" "$work/resume.log" || { echo "hydro did not continue from $last"; tail -30 "$work/resume.log"; exit 1; }
[ -s "$work/tiny/report.html" ] || exit 1
# A bad campaign is refused before anything runs.
if run "$root/tests/campaign/bad.toml" --out "$work/bad" > "$work/bad.log" 2>&1; then echo "bad.toml was accepted"; exit 1; fi
grep -q "\[orbits\] has no key 'lead_time' (did you mean 'lead_times'?)" "$work/bad.log" || { cat "$work/bad.log"; exit 1; }
[ ! -e "$work/bad" ] || { echo "a bad campaign created its run folder"; exit 1; }
# A study: two runs, one table.
run "$root/tests/campaign/tiny_study.toml" --out "$work/study" > "$work/study.log" 2>&1 || { tail -30 "$work/study.log"; exit 1; }
[ "$(wc -l < "$work/study/study.csv")" = 3 ] || { cat "$work/study/study.csv"; exit 1; }
head -1 "$work/study/study.csv" | grep -q "^run,materials.target.porosity.porosity,largest_remnant_fraction" || exit 1
echo "campaign_report: report with 7 figures; rerun idle; a lead-time change reran only the orbit stages; an interrupted hydro stage continued; bad file refused; study table of 2 runs"
