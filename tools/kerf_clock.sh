#!/bin/bash
# The jet-alone kerf against the clocks: one kerf scene (60 MPa, cells of 0.5 mm, 10 mm of travel at
# 2 m/min, the default jet) at each pair of pick speed-up and coupling rate, and its depth, width,
# cross-section and eroded cells, into docs/kerf_clock.csv (docs/decisions/jet-erosion-clock.md).
#
#   tools/kerf_clock.sh [--threads N] [--binary PATH] [--out DIR] [--csv FILE] [--reuse] [--repeats N]
#
# About half an hour on 2 threads per repeat: the runs at a speed-up of 30 and those at coupling rates
# near 1 are the long ones. --reuse takes a run folder as it is when it holds a completed run.
# --repeats N runs each clock N times at standoffs 0.5 % apart (as the cuts' repeats are at depths
# 0.5 % apart): the jet sits differently on the cells and the particles, and the table gives each
# quantity's mean over the repeats and, for depth, width and cross-section, its standard deviation
# (0 for one repeat).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
threads=2
binary="$root/build/jetpick"
out="$root/runs/kerf_clock"
csv="$root/docs/kerf_clock.csv"
reuse=0
repeats=1
while (($#)); do
  case "$1" in
    --threads) threads="$2"; shift 2 ;;
    --binary) binary="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --csv) csv="$2"; shift 2 ;;
    --reuse) reuse=1; shift ;;
    --repeats) repeats="$2"; shift 2 ;;
    *) echo "kerf_clock.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ "$repeats" =~ ^[1-9][0-9]?$ ]] || { echo "kerf_clock.sh: --repeats $repeats is not 1..99" >&2; exit 2; }
# speed-up, coupling rate
clocks=("300 0.05" "300 0.1" "300 0.2" "300 1.0" "100 0.1" "100 0.333" "100 1.0" "30 0.1")
mkdir -p "$out"
tmp="$csv.part"
echo "speed_up,coupling_rate,speed_up_over_coupling,repeats,depth_mm,depth_sd_mm,width_mm,width_sd_mm,area_mm2,area_sd_mm2,eroded_cells,eroded_by_jet,eroded_by_tension,wall_s" > "$tmp"
for c in "${clocks[@]}"; do
  read -r s f <<< "$c"
  dirs=()
  for ((k = 0; k < repeats; ++k)); do
    so=$(/usr/bin/python3 -c "print(f'{5.0 * (1 + 0.005 * ($k - 0.5 * ($repeats - 1))):.6g}')")
    dir="$out/s${s}_f${f}_so${so}"
    dirs+=("$dir")
    if ! { ((reuse)) && grep -q '"status": "completed"' "$dir/summary.json" 2>/dev/null; }; then
      "$binary" run --set scene.type=kerf --set jet.pressure_MPa=60 --set rock.voxel_mm=0.5 \
        --set pick.travel_mm=10 --set pick.speed_up="$s" --set jet.coupling_rate="$f" \
        --set jet.standoff_mm="$so" --set output.vtk_snapshots=0 \
        --out "$dir" --threads "$threads" --quiet
    fi
  done
  /usr/bin/python3 - "$s" "$f" "${dirs[@]}" >> "$tmp" <<'EOF'
import json, statistics, sys
su, f = float(sys.argv[1]), float(sys.argv[2])
runs = [json.load(open(d + "/summary.json")) for d in sys.argv[3:]]
def col(key):
    v = [r["kerf"][key] for r in runs]
    return statistics.mean(v), (statistics.stdev(v) if len(v) > 1 else 0.0)
(d, ds), (w, ws), (a, as_) = col("depth_mm"), col("width_mm"), col("area_mm2")
m = lambda key: statistics.mean(r["kerf"][key] for r in runs)
wall = statistics.mean(r["timing"]["wall_s"] for r in runs)
print(f"{su:g},{f:g},{su / f:.0f},{len(runs)},{d:.3f},{ds:.3f},{w:.2f},{ws:.2f},{a:.3f},{as_:.3f},"
      f"{m('eroded_cells'):.0f},{m('eroded_by_jet'):.0f},{m('eroded_by_tension'):.0f},{wall:.1f}")
EOF
done
mv "$tmp" "$csv"
cat "$csv"
