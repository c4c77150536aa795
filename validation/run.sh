#!/usr/bin/env bash
# Reruns the reference study's cases and the analytic checks, and rebuilds validation/REPORT.md from
# their outputs alone (tools/validation.py report).
#
#   bash validation/run.sh [--fidelity fast] [--repeats N] [--stability] [--out runs/validation]
#
# Sample runs:
#   bash validation/run.sh                          # the study's cases at fast, one run each (~40 min, 2 threads)
#   bash validation/run.sh --repeats 3 --stability  # three runs per case, and verify --stability (~2 h)
#   bash validation/run.sh --fidelity standard      # the forces at the finer preset (many hours)
#   bash validation/run.sh --smoke --out /tmp/v     # one case, coarse and short, the fast checks (~15 s)
#   bash validation/run.sh --resume                 # only the runs that did not complete, then the report
#   bash validation/run.sh --set pick.speed_up=100 --out runs/v100 --report runs/v100/REPORT.md
#                                                   # every case with a scene key changed (~3 times longer)
#
# Options:
#   --fidelity NAME   preset of every run (coarse, fast, standard, fine); default fast (smoke: coarse)
#   --repeats N       every case N times at depths 0.5 % apart, for a standard error; default 1
#   --out DIR         where the runs go; default runs/validation
#   --report FILE     the report; default validation/REPORT.md (smoke: DIR/REPORT.md)
#   --jobs N          runs at once, the threads split between them; default 1
#   --threads N       threads in all; default all cores
#   --resume          keep the runs that completed and the checks already in DIR
#   --stability       also run jetpick verify --stability (22-28 minutes on 2 threads)
#   --no-checks       skip jetpick verify (the report then says the checks were not run)
#   --smoke           one case (JCP, 60 MPa, d = 5 mm, 6 mm of cut) and the quick checks: CI's run
#   --binary PATH     the jetpick to run; default build/jetpick
#   --set KEY=VALUE   a scene key for every run, the pick-alone runs included (repeatable; over the
#                     preset, under the cases' own keys); the report lists it
#
# Exit codes: 0 when every run completed and every check passed (trends reproduced or not: the
# report says which), 1 when a check failed, 2 on bad options, 3 when a run failed.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

# The whole script is one function, read before it runs: editing this file while a long validation
# runs cannot change what the running one does.
main() {

fidelity="" repeats=1 out="runs/validation" report="" jobs=1 threads=0 resume=0 stability=0 checks=1 smoke=0
binary="$root/build/jetpick"
sets=()
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2; exit 2; }
need() { [[ $# -ge 2 && -n "$2" ]] || { echo "validation/run.sh: $1 needs a value" >&2; exit 2; }; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --fidelity) need "$@"; fidelity="$2"; shift 2 ;;
    --repeats) need "$@"; repeats="$2"; shift 2 ;;
    --out) need "$@"; out="$2"; shift 2 ;;
    --report) need "$@"; report="$2"; shift 2 ;;
    --jobs) need "$@"; jobs="$2"; shift 2 ;;
    --threads) need "$@"; threads="$2"; shift 2 ;;
    --binary) need "$@"; binary="$2"; shift 2 ;;
    --set) need "$@"; [[ "$2" == *=* ]] || { echo "validation/run.sh: --set needs KEY=VALUE, not '$2'" >&2; exit 2; }; sets+=("$2"); shift 2 ;;
    --resume) resume=1; shift ;;
    --stability) stability=1; shift ;;
    --no-checks) checks=0; shift ;;
    --smoke) smoke=1; shift ;;
    -h | --help) usage ;;
    *) echo "validation/run.sh: unknown option '$1'" >&2; usage ;;
  esac
done
for n in "$repeats" "$jobs" "$threads"; do
  [[ "$n" =~ ^[0-9]+$ ]] || { echo "validation/run.sh: '$n' is not a whole number" >&2; exit 2; }
done
((repeats >= 1 && repeats <= 9)) || { echo "validation/run.sh: --repeats must be 1 to 9" >&2; exit 2; }
((jobs >= 1)) || { echo "validation/run.sh: --jobs must be at least 1" >&2; exit 2; }
[[ -x "$binary" ]] || { echo "validation/run.sh: no jetpick at $binary (build it: cmake -S . -B build && cmake --build build -j2)" >&2; exit 2; }
python=/usr/bin/python3
[[ -x "$python" ]] || python=python3
if [[ -z "$fidelity" ]]; then fidelity=$([[ $smoke == 1 ]] && echo coarse || echo fast); fi
case "$fidelity" in coarse | fast | standard | fine) ;; *) echo "validation/run.sh: unknown fidelity '$fidelity' (coarse, fast, standard, fine)" >&2; exit 2 ;; esac
if [[ -z "$report" ]]; then report=$([[ $smoke == 1 ]] && echo "$out/REPORT.md" || echo "$root/validation/REPORT.md"); fi

start=$(date +%s)
earlier=0
if [[ $resume == 1 && -s "$out/run.json" ]]; then
  earlier=$("$python" -c 'import json, sys; print(int(json.load(open(sys.argv[1])).get("wall_s", 0)))' "$out/run.json" || echo 0)
fi
mkdir -p "$out"
if [[ $resume == 0 ]]; then rm -rf "$out/study" "$out/grooves_JSP" "$out/grooves_JFP" "$out/verify.json" "$out/stability.json"; fi
expand_args=(--repeats "$repeats")
[[ $smoke == 1 ]] && expand_args+=(--smoke)
for kv in "${sets[@]}"; do expand_args+=(--set "$kv"); done
"$python" "$root/tools/validation.py" expand "$root/validation/study.toml" "$out/study.toml" "${expand_args[@]}" || exit 2

# 1. The study's cases. A failed run is marked in results.csv and the report; carry on to the report.
sweep_args=(--out "$out/study" --fidelity "$fidelity" --jobs "$jobs" --threads "$threads")
[[ $resume == 1 ]] && sweep_args+=(--resume)
rc_runs=0
"$binary" sweep "$out/study.toml" "${sweep_args[@]}" || rc_runs=$?
if ((rc_runs == 2 || rc_runs == 4)); then echo "validation/run.sh: the sweep stopped (exit $rc_runs)" >&2; exit "$rc_runs"; fi

# 2. The grooves of the distance cases: one groove or two (trend 5).
for mode in JSP JFP; do
  mapfile -t dirs < <("$python" "$root/tools/validation.py" runs "$out/study" "$mode")
  if ((${#dirs[@]} > 1)); then "$binary" groove "${dirs[@]}" --out "$out/grooves_$mode" > /dev/null || rc_runs=3; fi
done

# 3. The analytic checks (REFERENCE.md sections B and C) and the stiff and extreme cases.
rc_checks=0
if [[ $checks == 1 ]]; then
  if [[ $smoke == 1 ]]; then names=(ucs gruneisen); else names=(ucs tension wave patch gruneisen water-hammer momentum jet-plate); fi
  if [[ $resume == 0 || ! -s "$out/verify.json" ]]; then
    "$binary" verify "${names[@]}" --json --threads "$threads" > "$out/verify.json.part" || rc_checks=$?
    mv "$out/verify.json.part" "$out/verify.json"
  fi
  if [[ $stability == 1 && ($resume == 0 || ! -s "$out/stability.json") ]]; then
    "$binary" verify --stability --json --threads "$threads" > "$out/stability.json.part" || rc_checks=$?
    mv "$out/stability.json.part" "$out/stability.json"
  fi
fi

# 4. The report.
version=$("$binary" --version 2>/dev/null | tail -n 1 || echo unknown)
set_args="" set_json=""
for kv in "${sets[@]}"; do set_args+=" --set $kv"; set_json+="${set_json:+, }$("$python" -c 'import json, sys; print(json.dumps(sys.argv[1]))' "$kv")"; done
cat > "$out/run.json" <<EOF
{"command": "bash validation/run.sh$([[ $smoke == 1 ]] && echo " --smoke") --fidelity $fidelity --repeats $repeats$([[ $stability == 1 ]] && echo " --stability")$set_args",
 "fidelity": "$fidelity", "repeats": $repeats, "set": [$set_json], "version": "$version",
 "date": "$(date -u +%Y-%m-%dT%H:%M:%SZ)", "machine": "$(nproc) cores, $(uname -m), $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo)",
 "wall_s": $(($(date +%s) - start + earlier))}
EOF
"$python" "$root/tools/validation.py" report "$out" --report "$report"

if ((rc_runs != 0)); then return 3; fi
if ((rc_checks != 0)); then return "$rc_checks"; fi
return 0
}

main "$@"
exit $?
