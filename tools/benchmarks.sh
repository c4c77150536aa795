#!/usr/bin/env bash
# Measures jetpick's speed and the default scene's figures on this machine and writes them to
# docs/benchmarks.md: the one place those numbers live (the README links to it).
#
#   bash tools/benchmarks.sh [--binary build/jetpick] [--threads 2] [--repeats 3]
#                            [--standins DIR] [--skip-default] [--out docs/benchmarks.md]
#
# In one sitting, alternating: `jetpick bench --json` and, when DIR holds the stand-in kernels
# (run.sh of a DualSPHysics-style SPH pair loop and a Drucker-Prager hex update), the stand-ins;
# their ratios are what compares across machines, whose absolute speed wanders by +-30 % within
# an hour. Then the built-in default scene at --fidelity fast, once, with its wall time, where the
# time went and its figures. Medians over the repeats; the machine's CPU and vector width are
# recorded with the build.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
binary="$root/build/jetpick"
threads=2
repeats=3
standins=""
[[ -f "$root/../shared/bench/run.sh" ]] && standins="$root/../shared/bench"
skip_default=0
out="$root/docs/benchmarks.md"
while (($#)); do
  case "$1" in
    --binary) binary=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --standins) standins=$2; shift 2 ;;
    --skip-default) skip_default=1; shift ;;
    --out) out=$2; shift 2 ;;
    *) echo "benchmarks.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ -x "$binary" ]] || { echo "benchmarks.sh: no jetpick at $binary (build it first)" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for r in $(seq 1 "$repeats"); do
  "$binary" bench --json --threads "$threads" > "$work/bench_$r.json"
  if [[ -n "$standins" ]]; then
    bash "$standins/run.sh" "$threads" > "$work/standin_$r.txt"
  fi
done
if ((skip_default == 0)); then
  "$binary" run --fidelity fast --threads "$threads" --quiet --out "$work/default" > /dev/null
fi

/usr/bin/python3 - "$work" "$out" "$threads" "$repeats" "$skip_default" "$standins" <<'EOF'
import glob, json, os, platform, re, statistics, subprocess, sys
work, out, threads, repeats, skip_default, standins = sys.argv[1:]
def median(xs): return statistics.median(xs) if xs else None
bench = [json.load(open(f)) for f in sorted(glob.glob(f"{work}/bench_*.json"))]
rock = [b["rock_element_steps_per_s"] for b in bench]
water = [b["sph_particle_steps_per_s"] for b in bench]
bytes_cell = bench[0].get("rock_bytes_per_element")
version = bench[0].get("version", {})
hex_s, sph_s = [], []
for f in sorted(glob.glob(f"{work}/standin_*.txt")):
    t = open(f).read()
    m = re.search(r"rock kernel: ([0-9.e+]+)", t); hex_s += [float(m.group(1))] if m else []
    m = re.search(r"water kernel: ([0-9.e+]+)", t); sph_s += [float(m.group(1))] if m else []
cpu = "unknown"
flags = ""
try:
    info = open("/proc/cpuinfo").read()
    m = re.search(r"model name\s*:\s*(.*)", info); cpu = m.group(1).strip() if m else cpu
    m = re.search(r"flags\s*:\s*(.*)", info); flags = m.group(1) if m else ""
except OSError:
    pass
width = "AVX-512" if "avx512f" in flags.split() else ("AVX2" if "avx2" in flags.split() else "no AVX2")
def g(x, fmt="{:.3g}"): return "—" if x is None else fmt.format(x)
lines = [
    "# Benchmarks",
    "",
    "Written by `tools/benchmarks.sh`; rerun it to measure this machine. Machines differ from session to",
    "session and wander by ±30 % within an hour, so what compares is the ratio to the stand-in kernels",
    "measured in the same sitting, not the absolute figures.",
    "",
    f"- Machine: {cpu}, {os.cpu_count()} cores, vector width {width}.",
    f"- Build: {version.get('git', '?')}{' (dirty)' if version.get('dirty') else ''}, {version.get('build_type', '?')}.",
    f"- {threads} threads; medians of {len(bench)} alternating repeats.",
    "",
    "## Kernels",
    "",
    "| kernel | jetpick | stand-in | ratio | runs (jetpick) |",
    "| --- | --- | --- | --- | --- |",
]
mr, mw, mh, ms = median(rock), median(water), median(hex_s), median(sph_s)
lines.append(f"| rock, element-steps/s | {g(mr)} | {g(mh)} | {g(mr / mh if mr and mh else None, '{:.2f}x')} | "
             + ", ".join(g(x) for x in rock) + " |")
lines.append(f"| water, particle-steps/s | {g(mw)} | {g(ms)} | {g(mw / ms if mw and ms else None, '{:.2f}x')} | "
             + ", ".join(g(x) for x in water) + " |")
lines += ["", f"Rock memory: {g(bytes_cell, '{:.1f}')} bytes per cell (every array, index table and the OpenVDB grids).",
          "The stand-ins: " + ("`run.sh` of the project's stand-in kernels." if standins else "not found; ratios not measured.")]
if skip_default == "0":
    s = json.load(open(f"{work}/default/summary.json"))
    t, f, gr, jet = s["timing"], s["force"], s["groove"], s.get("jet", {})
    pm = t["per_module_s"]
    lines += ["", "## The default scene at `--fidelity fast`", "",
              "`jetpick run --fidelity fast` (JCP, 40 MPa, d = 10 mm, 80 mm of cut), one run:", "",
              "| figure | value |", "| --- | --- |",
              f"| wall time | {t['wall_s']:.1f} s on {t['threads']} threads |",
              f"| rock, pick, water, output | {pm['rock']:.1f}, {pm['pick']:.1f}, {pm['jet']:.1f}, {pm['output']:.1f} s |",
              f"| Fc mean, mean peak | {f['cutting_mean_N']:.0f} N, {f['cutting_peak_N']:.0f} N ({f['chips']} chips) |",
              f"| Fn mean | {f['normal_mean_N']:.0f} N |",
              f"| groove area | {gr['area_mm2']:.1f} mm² |",
              f"| specific energy | {s['specific_energy_MJ_per_m3']:.2f} MJ/m³ |",
              f"| jet's push on the rock | {jet.get('force_on_rock_mean_N', float('nan')):.1f} N |",
              f"| energy balance error | {s['energy']['balance_error_rel']:.1e} |",
              "",
              "One run is one sample of the chip sequence; its spread and the error against `standard` are",
              "`jetpick converge`'s (README, \"Error against run time\"). The dominant frequency of the force",
              "follows the cell size, and the jet's effect the pick's speed-up (`validation/REPORT.md`):",
              "neither is converged in those knobs."]
open(out, "w").write("\n".join(lines) + "\n")
print(f"benchmarks.sh: wrote {out}")
EOF
