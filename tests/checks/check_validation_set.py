#!/usr/bin/env python3
"""Checks `validation/run.sh --set KEY=VALUE` without running a cut: the expanded study carries the
key in its [set], `jetpick sweep --expand` of it gives the key to every run, the pick-alone runs
included, and a malformed --set stops run.sh with exit code 2 before anything is written.

Usage: check_validation_set.py SOURCE_DIR JETPICK WORK_DIR
"""
import os
import shutil
import subprocess
import sys
import tomllib

source, binary, work = sys.argv[1], sys.argv[2], sys.argv[3]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
study = os.path.join(work, "study.toml")
subprocess.run([sys.executable, os.path.join(source, "tools", "validation.py"), "expand",
                os.path.join(source, "validation", "study.toml"), study, "--set", "pick.speed_up=100",
                "--set", "water.kernel=cubic"], check=True)
with open(study, "rb") as f:
    expanded = tomllib.load(f)
check(expanded.get("set") == {"pick.speed_up": 100, "water.kernel": "cubic"},
      f"[set] of the expanded study (a number and a bare string): {expanded.get('set')}")
out = os.path.join(work, "sweep")
subprocess.run([binary, "sweep", study, "--out", out, "--fidelity", "fast", "--expand", "--quiet"], check=True,
               stdout=subprocess.DEVNULL)
with open(os.path.join(out, "commands.txt")) as f:
    commands = [line for line in f.read().splitlines() if line.strip()]
alone = [c for c in commands if "alone-" in c]
check(len(commands) == 20, f"20 runs in the expanded sweep, not {len(commands)}")
check(len(alone) == 4, f"4 pick-alone runs, not {len(alone)}")
check(all("pick.speed_up=100" in c and "water.kernel=cubic" in c for c in commands),
      "every run, the pick alone included, has both keys")

# A malformed --set: exit 2, a message, nothing written.
bad = os.path.join(work, "bad")
r = subprocess.run(["bash", os.path.join(source, "validation", "run.sh"), "--set", "pick.speed_up", "--out", bad,
                    "--binary", binary], capture_output=True, text=True)
check(r.returncode == 2, f"run.sh --set without '=': exit {r.returncode}")
check("--set needs KEY=VALUE" in r.stderr, f"its message: {r.stderr.strip()}")
check(not os.path.exists(bad), "nothing written for a malformed --set")
# An unknown key: the sweep refuses it, naming the key (exit 2), before any run.
r = subprocess.run(["bash", os.path.join(source, "validation", "run.sh"), "--set", "pick.no_such_key=1", "--out", bad,
                    "--binary", binary, "--no-checks"], capture_output=True, text=True)
check(r.returncode == 2, f"run.sh --set of an unknown key: exit {r.returncode}")
check("pick.no_such_key" in r.stderr, f"its message names the key: {r.stderr.strip()[-300:]}")
check(not os.path.exists(os.path.join(bad, "study", "runs")), "no run folder for an unknown key")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("validation/run.sh --set: all checks passed")
