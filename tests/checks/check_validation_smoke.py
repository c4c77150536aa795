#!/usr/bin/env python3
"""Checks the report of `validation/run.sh --smoke` against the run's own files.

The smoke run is one validation case (JCP, 60 MPa, d = 5 mm) and its pick-alone baseline at the
coarse preset, and the quick checks. The report must carry the case's decrease rate as results.csv
has it and as the two summaries give it, mark trends 6 and 7 (the only ones one case measures) and
no other, list the checks as verify.json has them, and draw its pictures.

Usage: check_validation_smoke.py RUN_DIR
"""
import csv
import json
import os
import re
import sys

run = sys.argv[1]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


with open(os.path.join(run, "study", "results.csv")) as f:
    rows = list(csv.DictReader(f))
jet = [r for r in rows if r["mode"] == "JCP"]
alone = [r for r in rows if r["mode"] == "none"]
check(len(jet) == 1 and len(alone) == 1, f"one JCP run and one pick-alone run: {len(jet)}, {len(alone)}")
check(all(r["status"] == "completed" for r in rows), "every run completed")
with open(os.path.join(run, "study", "runs", jet[0]["run"], "summary.json")) as f:
    fj = json.load(f)["force"]["cutting_mean_N"]
with open(os.path.join(run, "study", "runs", alone[0]["run"], "summary.json")) as f:
    fa = json.load(f)["force"]["cutting_mean_N"]
rate = 100.0 * (fa - fj) / fa
check(abs(rate - float(jet[0]["decrease_rate_pct"])) < 1e-6, f"decrease rate {rate} against results.csv")

with open(os.path.join(run, "REPORT.md")) as f:
    text = f.read()
row = re.search(r"^\| 60 MPa \| 33\.46 % \| (-?[0-9.]+) % \| ([-+][0-9.]+) \|", text, re.M)
check(row is not None, "the JCP table's 60 MPa row")
if row:
    check(abs(float(row.group(1)) - rate) < 0.051, f"report {row.group(1)} % against {rate:.2f} %")
    check(abs(float(row.group(2)) - (rate - 33.46)) < 0.051, "difference from the study")
check("| fast |" not in text and "| fidelity | coarse |" in text, "the fidelity it came from")
marks = dict(re.findall(r"^\| ([1-7]) \| .*? \| \**([a-z ]+?)\** \|$", text, re.M))
check(len(marks) == 7, f"seven trends in the table: {marks}")
check(all(marks.get(str(i)) == "not measured" for i in range(1, 6)), f"trends 1-5 not measured: {marks}")
check(all(marks.get(str(i)) in ("reproduced", "not reproduced") for i in (6, 7)), f"trends 6, 7 measured: {marks}")

with open(os.path.join(run, "verify.json")) as f:
    verify = json.load(f)
for r in verify:
    want = f"| `{r['name']}` |"
    check(want in text, f"check {r['name']} in the report")
check({r["name"] for r in verify} >= {"ucs", "gruneisen.formula"}, "the quick checks ran")
for name in ("decrease_vs_pressure.png", "spectra.png", "force_history.png"):
    path = os.path.join(run, "report", name)
    check(os.path.exists(path) and os.path.getsize(path) > 10000, f"picture {name}")
    check(f"](report/{name})" in text, f"picture {name} linked")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print(f"validation smoke: report matches the run (decrease rate {rate:.1f} %)")
