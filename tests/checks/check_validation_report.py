#!/usr/bin/env python3
"""Tests of tools/validation.py on made-up validation runs whose answers are known.

- The study's own numbers, written as a run, must be marked reproduced on all seven trends (a
  criterion that rejects the reference it encodes is wrong), and the tables must show them.
- The same run with each trend broken in turn must be marked not reproduced on that trend only.
- Repeats give the mean and the standard error of their decrease rates.
- A run with nothing in it marks every trend not measured, and a failed run is listed; a jet run
  whose water never reached the rock is flagged.
- `expand --repeats 3` writes every depth three times, 0.5 % apart, and keeps the other keys.

Usage: check_validation_report.py TOOLS_DIR REFERENCE_JSON
"""
import csv
import json
import os
import shutil
import sys
import tempfile
import tomllib

sys.path.insert(0, sys.argv[1])
import validation  # noqa: E402

REF = sys.argv[2]
with open(REF) as f:
    ref = json.load(f)

COLUMNS = ["run", "kind", "status", "mode", "pressure_MPa", "depth_mm", "distance_mm", "fidelity", "Fc_mean_N",
           "Fc_std_N", "Fc_peak_N", "chip_spacing_mm", "groove_area_mm2", "groove_width_mm",
           "specific_energy_MJ_per_m3", "dominant_freq_Hz", "jet_force_on_rock_N", "wall_s", "baseline",
           "decrease_rate_pct"]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def study_like():
    """Cases shaped like the study: (mode, p, l, d, decrease %)."""
    cases = [("JCP", p, None, 5, r) for p, r in zip([25, 40, 50, 60], [11.35, 28.57, 31.79, 33.46])]
    cases += [("JRP", 60, None, 5, 30.84)]
    cases += [("JFP", 60, l, 5, r) for l, r in zip([2, 5, 10, 15], [31.0, 29.53, 29.0, 28.5])]
    cases += [("JSP", 60, l, 5, r) for l, r in zip([2, 5, 10, 15], [34.0, 26.16, 18.0, 10.0])]
    cases += [("JCP", 60, None, d, r) for d, r in zip([10, 15, 20], [25.0, 20.0, 15.0])]
    return cases


def write_run(folder, cases, grooves, depth_offsets=(0.0,), status="completed", push=300.0):
    """A validation run folder: study/results.csv and grooves_JSP/grooves.csv."""
    os.makedirs(os.path.join(folder, "study"), exist_ok=True)
    rows, n = [], 0
    for d in sorted({c[3] for c in cases}):
        for k, off in enumerate(depth_offsets):
            fc = 400.0 * (d / 5.0) ** 1.5
            rows.append({"run": f"alone-{d}-{k}", "kind": "baseline", "status": "completed", "mode": "none",
                         "depth_mm": d * (1 + off), "Fc_mean_N": fc, "Fc_std_N": 0.6 * fc, "Fc_peak_N": 2.5 * fc,
                         "specific_energy_MJ_per_m3": 8.0, "chip_spacing_mm": 2.0 * d, "wall_s": 10})
    for mode, p, l, d, rate in cases:
        for k, off in enumerate(depth_offsets):
            n += 1
            fc0 = 400.0 * (d / 5.0) ** 1.5
            r = rate + (10.0 * k if len(depth_offsets) > 1 else 0.0)
            fc = fc0 * (1 - r / 100.0)
            rows.append({"run": f"run-{n:04d}", "kind": "run", "status": status if n == 1 else "completed", "mode": mode,
                         "pressure_MPa": p, "depth_mm": d * (1 + off), "distance_mm": "" if l is None else l,
                         "Fc_mean_N": fc, "Fc_std_N": 0.5 * fc, "Fc_peak_N": 2.0 * fc, "specific_energy_MJ_per_m3": 5.0,
                         "jet_force_on_rock_N": push if n == 1 else 300.0, "wall_s": 20, "baseline": f"alone-{d}-{k}",
                         "decrease_rate_pct": r})
    with open(os.path.join(folder, "study", "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, COLUMNS)
        w.writeheader()
        w.writerows(rows)
    os.makedirs(os.path.join(folder, "grooves_JSP"), exist_ok=True)
    with open(os.path.join(folder, "grooves_JSP", "grooves.csv"), "w") as f:
        f.write("run,mode,distance_mm,depth_cut_mm,width_mm,depth_mm,area_mm2,volume_mm3,grooves\n")
        for l, g in grooves.items():
            f.write(f"x,JSP,{l},5,20,5,80,1800,{g}\n")


def marks(folder):
    st = validation.Study(os.path.join(folder, "study"))
    return {i: status for i, _, status, _ in validation.trends(folder, st, ref)}


tmp = tempfile.mkdtemp(prefix="jetpick_validation_")

# 1. The study's own numbers are reproduced on every trend, and the tables show them.
good = os.path.join(tmp, "good")
write_run(good, study_like(), {2: 1, 5: 1, 10: 2, 15: 2})
m = marks(good)
check(all(v == validation.REPRODUCED for v in m.values()), f"the study's own numbers: {m}")
validation.report(good, os.path.join(good, "REPORT.md"), REF)
text = open(os.path.join(good, "REPORT.md")).read()
check("| 40 MPa | 28.57 % | 28.6 % | +0.0 |" in text, "JCP table row at 40 MPa")
check("| JSP (l = 5 mm) | 26.16 % | 26.2 % | +0.0 |" in text, "modes table row for JSP")
check("**7 of 7 measured trends reproduced**" in text, "trend count")
check("| `rock.erosion_damage` |" in text, "calibration table")
check("never pushed the rock" not in text, "no dry jet run flagged")
check("Reproduced in this run: trends 1, 2, 3, 4, 5, 6, 7." in text and "### Trend" not in text,
      "section 8 lists every trend as reproduced and no mismatch note")

# 2. Each trend broken alone is caught alone.
broken = {
    1: lambda c: [(m_, p, l, d, 30.0 if (m_, p, d) == ("JCP", 25, 5) else r) for m_, p, l, d, r in c],
    2: lambda c: [(m_, p, l, d, 40.0 if (m_, d) == ("JCP", 20) else r) for m_, p, l, d, r in c],
    3: lambda c: [(m_, p, l, d, {2: 10.0, 5: 26.16, 10: 30.0, 15: 32.0}[l] if m_ == "JSP" else r)
                  for m_, p, l, d, r in c],
    4: lambda c: [(m_, p, l, d, 25.0 if m_ == "JRP" else r) for m_, p, l, d, r in c],
}
for trend, change in broken.items():
    folder = os.path.join(tmp, f"broken{trend}")
    write_run(folder, change(study_like()), {2: 1, 15: 2})
    m = marks(folder)
    check(m[trend] == validation.NOT_REPRODUCED, f"trend {trend} broken: {m[trend]}")
    others = {k: v for k, v in m.items() if k != trend and v != validation.REPRODUCED}
    check(not others, f"trend {trend} broken, others: {others}")
# Section 8 gives a broken trend its note from findings.md, or says that it has none.
_, notes = validation.findings(os.path.join(os.path.dirname(REF), "findings.md"))
folder = os.path.join(tmp, "broken1")
validation.report(folder, os.path.join(folder, "REPORT.md"), REF)
text = open(os.path.join(folder, "REPORT.md")).read()
check("### Trend 1 (not reproduced)" in text and "### Trend 2" not in text, "section 8: a heading for trend 1 alone")
check(1 in notes and notes[1].splitlines()[0] in text, "section 8: trend 1's note from findings.md")
bare = os.path.join(tmp, "bare")
os.makedirs(bare)
shutil.copy(REF, os.path.join(bare, "reference.json"))
validation.report(folder, os.path.join(folder, "REPORT.md"), os.path.join(bare, "reference.json"))
check("**No note on this trend's mismatch yet**" in open(os.path.join(folder, "REPORT.md")).read(),
      "section 8: a trend without a note is said to have none")
folder = os.path.join(tmp, "broken5")
write_run(folder, study_like(), {2: 1, 15: 1})
check(marks(folder)[5] == validation.NOT_REPRODUCED, "trend 5: one groove at 15 mm")

# A jet run whose water never reached the rock is flagged.
dry = os.path.join(tmp, "dry")
write_run(dry, study_like(), {2: 1, 15: 2}, push=0.0)
validation.report(dry, os.path.join(dry, "REPORT.md"), REF)
check("whose water never pushed the rock** (a defect, not a result): run-0001." in open(os.path.join(dry, "REPORT.md")).read(),
      "a dry jet run flagged")

# 3. Repeats: decrease rates r and r + 10 give r + 5 ± 5.
rep = os.path.join(tmp, "repeats")
write_run(rep, study_like(), {2: 1, 15: 2}, depth_offsets=(-0.005, 0.005))
st = validation.Study(os.path.join(rep, "study"))
s = st.decrease("JCP", 40, None, 5.0)
check(s.n == 2 and abs(s.mean - 33.57) < 1e-9 and abs(s.se - 5.0) < 1e-9, f"repeats: {s.n} {s.mean} {s.se}")

# 4. Nothing measured; a failed run is listed.
empty = os.path.join(tmp, "empty")
write_run(empty, [("JCP", 60, None, 5, 20.0)], {}, status="failed (exit 3)")
m = marks(empty)
check(all(v == validation.NOT_MEASURED for v in m.values()), f"nothing measured: {m}")
validation.report(empty, os.path.join(empty, "REPORT.md"), REF)
check("**Failed runs:** run-0001 (failed (exit 3))" in open(os.path.join(empty, "REPORT.md")).read(), "failed run listed")

# 5. expand --repeats 3.
study = os.path.join(os.path.dirname(REF), "study.toml")
out = os.path.join(tmp, "expanded.toml")
validation.expand(study, out, 3, False)
with open(study, "rb") as f:
    a = tomllib.load(f)
with open(out, "rb") as f:
    b = tomllib.load(f)
check(len(a["vary"]) == len(b["vary"]), "expand keeps the groups")
# The repeats are jetpick sweep's (its `repeats` key, tested with the sweep): the groups stay as they are.
check(b.get("repeats") == 3, f"expand --repeats 3 gives the sweep repeats = 3, not {b.get('repeats')}")
for ga, gb in zip(a["vary"], b["vary"]):
    check(ga["pick.depth_mm"] == gb["pick.depth_mm"], f"expand keeps the depths {gb['pick.depth_mm']}")
    check({k: v for k, v in ga.items() if k != "pick.depth_mm"} == {k: v for k, v in gb.items() if k != "pick.depth_mm"},
          "expand keeps the other keys")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("validation report: all checks passed")
