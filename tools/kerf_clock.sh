#!/bin/bash
# The jet-alone kerf against the clocks: one kerf scene (60 MPa, cells of 0.5 mm, 10 mm of travel at
# 2 m/min, the default jet) at each pair of pick speed-up and coupling rate, and its depth, width,
# cross-section and eroded cells, into docs/kerf_clock.csv (docs/decisions/jet-erosion-clock.md).
#
#   tools/kerf_clock.sh [--threads N] [--binary PATH] [--out DIR] [--csv FILE] [--reuse]
#
# About twenty minutes on 2 threads: the runs at a speed-up of 30 and those at coupling rates near 1
# are the long ones. --reuse takes a clock's run folder as it is when it holds a completed run.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
threads=2
binary="$root/build/jetpick"
out="$root/runs/kerf_clock"
csv="$root/docs/kerf_clock.csv"
reuse=0
while (($#)); do
  case "$1" in
    --threads) threads="$2"; shift 2 ;;
    --binary) binary="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --csv) csv="$2"; shift 2 ;;
    --reuse) reuse=1; shift ;;
    *) echo "kerf_clock.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
# speed-up, coupling rate
clocks=("300 0.05" "300 0.1" "300 0.2" "300 1.0" "100 0.1" "100 0.333" "100 1.0" "30 0.1")
mkdir -p "$out"
tmp="$csv.part"
echo "speed_up,coupling_rate,speed_up_over_coupling,depth_mm,width_mm,area_mm2,eroded_cells,eroded_by_jet,eroded_by_tension,wall_s" > "$tmp"
for c in "${clocks[@]}"; do
  read -r s f <<< "$c"
  dir="$out/s${s}_f${f}"
  if ! { ((reuse)) && grep -q '"status": "completed"' "$dir/summary.json" 2>/dev/null; }; then
    "$binary" run --set scene.type=kerf --set jet.pressure_MPa=60 --set rock.voxel_mm=0.5 \
      --set pick.travel_mm=10 --set pick.speed_up="$s" --set jet.coupling_rate="$f" \
      --out "$dir" --threads "$threads" --quiet
  fi
  /usr/bin/python3 - "$dir/summary.json" "$s" "$f" >> "$tmp" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
k = s["kerf"]
su, f = float(sys.argv[2]), float(sys.argv[3])
print(f"{su:g},{f:g},{su / f:.0f},{k['depth_mm']:.3f},{k['width_mm']:.2f},{k['area_mm2']:.3f},"
      f"{k['eroded_cells']},{k['eroded_by_jet']},{k['eroded_by_tension']},{s['timing']['wall_s']:.1f}")
EOF
done
mv "$tmp" "$csv"
cat "$csv"
