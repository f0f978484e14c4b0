#!/usr/bin/env bash
# Localization and full SLAM on real data (issues 4 and 5), printed as tables:
#  (a) the real Mbot log ../shared/botlab/logs/sweep_drive_square_10mx10m_5cm.log (its own ODOMETRY):
#      localization on the course map maps/drive_square_10mx10m_5cm.map and full SLAM, against the
#      motion-capture TRUE_POSE (start aligned), plain and, as a separate diagnostic, with truth read
#      later by a time offset (the lag evidence: raw odometry's heading error against the offset).
#  (b) the corrected Intel Research Lab log (CARMEN) imported with carmen2lcm --odom-noise at two noise
#      levels x three seeds: full SLAM against the corrected poses (TRUE_POSE) next to odometry's error,
#      and localization on the map built from the corrected poses (mapping-only on TRUE_POSE).
# Usage: scripts/real_data_benchmark.sh [BUILD_DIR (default build)] [WORK_DIR (default out/real_data)]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build}" && pwd)"
WORK="${2:-$ROOT/out/real_data}"
SHARED="$(dirname "$ROOT")/shared"
[[ -d "$SHARED" ]] || SHARED=/work/shared
SLAM="$BUILD/src/slam/slam_main"
EVAL="$BUILD/bin/slam_eval"
C2L="$BUILD/bin/carmen2lcm"
for t in "$SLAM" "$EVAL" "$C2L"; do [[ -x "$t" ]] || { echo "real_data_benchmark: $t is not built" >&2; exit 1; }; done
mkdir -p "$WORK"
row() {  # row LABEL DIR LOG [slam_eval flags]: one table row from slam_eval --json
  local label="$1" dir="$2" log="$3"; shift 3
  "$EVAL" "$dir" --log "$log" --json "$@" > "$dir/eval.json"
  python3 - "$label" "$dir/eval.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[2])); t = j["trajectory"]; o = j["odometry"]
k = "trajectory_with_offset" if "trajectory_with_offset" in j else None
line = "%-34s traj mean %7.2f RMSE %7.2f max %7.2f cm hdg %5.2f deg | odom RMSE %7.2f cm | x%.1f" % (
    sys.argv[1], 100 * t["mean_m"], 100 * t["rmse_m"], 100 * t["max_m"], t["mean_heading_deg"],
    100 * o["rmse_m"], o["rmse_m"] / max(t["rmse_m"], 1e-9))
if k:
    w = j[k]; ow = j["odometry_with_offset"]
    line += "\n%-34s traj mean %7.2f RMSE %7.2f max %7.2f cm hdg %5.2f deg | odom RMSE %7.2f cm hdg %5.2f deg" % (
        "   truth +%.2f s" % j["truth_time_offset_s"], 100 * w["mean_m"], 100 * w["rmse_m"], 100 * w["max_m"],
        w["mean_heading_deg"], 100 * ow["rmse_m"], ow["mean_heading_deg"])
print(line)
PY
}

MLOG="$SHARED/botlab/logs/sweep_drive_square_10mx10m_5cm.log"
MMAP="$SHARED/botlab/maps/drive_square_10mx10m_5cm.map"
if [[ -f "$MLOG" && -f "$MMAP" ]]; then
  echo "== (a) real Mbot log: $(basename "$MLOG") vs motion capture (start aligned)"
  "$SLAM" --localization-only "$MMAP" --log "$MLOG" --out "$WORK/mbot_loc" --no-progress -q
  "$SLAM" --log "$MLOG" --out "$WORK/mbot_slam" --no-progress -q
  row "localization (course map)" "$WORK/mbot_loc" "$MLOG" --truth-time-offset 0.3
  row "full SLAM" "$WORK/mbot_slam" "$MLOG" --truth-time-offset 0.3
  echo "-- lag evidence: raw ODOMETRY's heading error against TRUE_POSE read later by an offset"
  for off in 0 0.1 0.2 0.3 0.4 0.5 0.6 0.8; do
    "$EVAL" "$WORK/mbot_loc" --log "$MLOG" --json --truth-time-offset "$off" | python3 -c "
import json,sys; j=json.load(sys.stdin); o=j.get('odometry_with_offset', j['odometry']); t=j.get('trajectory_with_offset', j['trajectory'])
print('   offset %4.1f s: odometry heading mean %5.2f deg, RMSE %5.2f deg | localization mean %5.2f cm' % ($off, o['mean_heading_deg'], o['rmse_heading_deg'], 100*t['mean_m']))"
  done
else
  echo "== (a) skipped: no $MLOG"
fi

ILOG="$SHARED/datasets/intel-corrected.log.gz"
if [[ -f "$ILOG" ]]; then
  echo "== (b) Intel Research Lab (corrected log, synthetic odometry noise) vs the corrected poses"
  # The Intel moves 0.55 m and 0.3 rad between scans (the Mbot: 5 cm): wider action noise, 10 cm
  # cells, a 10 cm hit spread and scan-to-map refinement.
  INTEL=(--map-width 80 --map-height 80 --map-resolution 0.1 --sigma-hit 0.1 --alpha1 0.05 --alpha2 0.05
         --alpha3 0.05 --alpha4 0.05 --particles-every 0 --no-progress -q)
  "$C2L" "$ILOG" "$WORK/intel_clean.log" > /dev/null 2>&1
  "$SLAM" --mapping-only --pose-channel TRUE_POSE --log "$WORK/intel_clean.log" --out "$WORK/intel_truth_map" \
    --map-width 80 --map-height 80 --map-resolution 0.1 --no-progress -q
  START="$("$BUILD/bin/log2tum" "$WORK/intel_clean.log" "$WORK/intel_truth.tum" --channel TRUE_POSE > /dev/null &&
           head -1 "$WORK/intel_truth.tum" | python3 -c "import sys,math; v=list(map(float,sys.stdin.read().split())); print(v[1],v[2],2*math.atan2(v[6],v[7]))")"
  for LEVEL in low:0.01,0.01,0.01,0.01 high:0.05,0.05,0.05,0.05; do
    for SEED in 1 2 3; do
      N="intel_${LEVEL%%:*}_$SEED"
      "$C2L" --odom-noise "${LEVEL#*:}" --seed "$SEED" "$ILOG" "$WORK/$N.log" > /dev/null 2>&1
      "$SLAM" --log "$WORK/$N.log" --out "$WORK/${N}_slam" --refine "${INTEL[@]}"
      "$SLAM" --localization-only "$WORK/intel_truth_map/map.map" --initial-pose $START --log "$WORK/$N.log" \
        --out "$WORK/${N}_loc" "${INTEL[@]}"
      row "$N (noise ${LEVEL#*:}) SLAM" "$WORK/${N}_slam" "$WORK/$N.log"
      row "$N localization" "$WORK/${N}_loc" "$WORK/$N.log"
    done
  done
else
  echo "== (b) skipped: no $ILOG"
fi
