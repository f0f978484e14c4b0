#!/usr/bin/env bash
# Localization and full SLAM on real data, printed as tables:
#  (a) the real Mbot log ../shared/botlab/logs/sweep_drive_square_10mx10m_5cm.log (its own ODOMETRY):
#      localization on the course map maps/drive_square_10mx10m_5cm.map and full SLAM from scratch,
#      default settings, against the motion-capture TRUE_POSE: as logged (start aligned, the plain
#      figure), and as separate rows with the truth corrected from the motion alone (slam_eval): read at
#      its lag measured against ODOMETRY (and the gyro), re-stamped at its constant frame rate, and its
#      lag followed in 3 s windows; each start aligned and least-squares aligned (evo_ape -a).
#      Then seeds 1-5 of the variants tried (scan stamp convention, the scan-matching front end, mapping
#      after motion, model parameters, particles).
#  (b) the corrected Intel Research Lab log (CARMEN) imported with carmen2lcm --odometry-noise at two noise
#      levels x three seeds: graph SLAM against the corrected poses (TRUE_POSE) next to odometry's error,
#      and localization on the map built from the corrected poses; runs scripts/intel_noise_benchmark.sh.
# Usage: scripts/real_data_benchmark.sh [BUILD_DIR (default build)] [WORK_DIR (default out/real_data)]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build}" && pwd)"
WORK="${2:-$ROOT/out/real_data}"
SHARED="$(dirname "$ROOT")/shared"
[[ -d "$SHARED" ]] || SHARED=/work/shared
SLAM="$BUILD/bin/slam_main"
EVAL="$BUILD/bin/slam_eval"
L2T="$BUILD/bin/log2tum"
C2L="$BUILD/bin/carmen2lcm"
for t in "$SLAM" "$EVAL" "$C2L" "$L2T"; do [[ -x "$t" ]] || { echo "real_data_benchmark: $t is not built" >&2; exit 1; }; done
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
# Section (a) rows: the plain figures first, then each correction of the motion-capture truth as its own
# row (slam_eval --truth-time-offset auto --truth-restamp --truth-follow-drift --best-fit).
row_a() {  # row_a LABEL DIR
  "$EVAL" "$2" --log "$MLOG" --json --truth-time-offset auto --truth-restamp --truth-follow-drift --best-fit \
    > "$2/eval.json"
  python3 - "$1" "$2/eval.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[2]))
rows = [("as logged", ""), ("at the measured lag %+.3f s" % j["truth_time_offset_s"], "_with_offset"),
        ("re-stamped at %.2f Hz, lag %+.3f s" % (1 / j["truth_restamp"]["period_s"], j["truth_restamp"]["offset"]["offset_s"]),
         "_restamped"),
        ("re-stamped, lag followed in 3 s windows", "_restamped_drift")]
print(sys.argv[1])
for name, k in rows:
    for fit in ("", "_best_fit"):
        t, o = j["trajectory" + k + fit], j["odometry" + k + fit]
        print("   truth %-40s %-9s mean %6.2f RMSE %6.2f max %6.2f cm hdg %5.2f deg | odometry mean %6.2f RMSE %6.2f cm" % (
            name, "best-fit" if fit else "start", 100 * t["mean_m"], 100 * t["rmse_m"], 100 * t["max_m"],
            t["mean_heading_deg"], 100 * o["mean_m"], 100 * o["rmse_m"]))
PY
}
seeds_a() {  # seeds_a LABEL [slam_main flags]: seeds 1-5, min..max of the start-aligned figures
  local label="$1"; shift
  for s in 1 2 3 4 5; do
    "$SLAM" --log "$MLOG" --out "$WORK/mbot_seed_$s" --no-progress -q --seed "$s" "$@"
    "$EVAL" "$WORK/mbot_seed_$s" --log "$MLOG" --json --truth-time-offset auto --truth-restamp --truth-follow-drift \
      > "$WORK/mbot_seed_$s/eval.json"
  done
  python3 - "$label" "$WORK" <<'PY'
import json, sys
J = [json.load(open("%s/mbot_seed_%d/eval.json" % (sys.argv[2], s))) for s in range(1, 6)]
def rng(k, m):
    v = [100 * j[k][m] for j in J]; return "%5.2f..%5.2f" % (min(v), max(v))
print("%-46s seeds 1-5, mean / RMSE (cm): as logged %s / %s | lag %s / %s | re-stamped %s / %s | lag followed %s / %s" % (
    sys.argv[1], rng("trajectory", "mean_m"), rng("trajectory", "rmse_m"), rng("trajectory_with_offset", "mean_m"),
    rng("trajectory_with_offset", "rmse_m"), rng("trajectory_restamped", "mean_m"), rng("trajectory_restamped", "rmse_m"),
    rng("trajectory_restamped_drift", "mean_m"), rng("trajectory_restamped_drift", "rmse_m")))
PY
}
if [[ -f "$MLOG" && -f "$MMAP" ]]; then
  echo "== (a) real Mbot log: $(basename "$MLOG") vs motion capture (TRUE_POSE)"
  # Default settings throughout: slam_main detects from the log that LIDAR's utime marks the END of each
  # revolution (--scan-start-offset auto) and spreads the beams over the period before it.
  "$SLAM" --localization-only "$MMAP" --log "$MLOG" --out "$WORK/mbot_loc" --no-progress
  # Full SLAM with the real-robot setting of scripts/mbot_robot.sh, config/slam_main_mbot.yaml (this lidar reads long
  # near walls; slam_main's symmetric default of 1 suits the simulator's exact lidar, rows below).
  REAL=(--config "$ROOT/config/slam_main_mbot.yaml")
  "$SLAM" --log "$MLOG" --out "$WORK/mbot_slam" --no-progress -q "${REAL[@]}"
  "$EVAL" "$WORK/mbot_loc" --log "$MLOG" --truth-time-offset auto --truth-restamp --truth-follow-drift | grep '^#'
  row_a "localization on the course map (default seed; target: mean <= 5 cm)" "$WORK/mbot_loc"
  row_a "full SLAM from scratch, config/slam_main_mbot.yaml (default seed; target: RMSE <= 5 cm)" "$WORK/mbot_slam"
  # The baseline on the same run: the SLAM the robot itself ran when the log was recorded (its SLAM_POSE).
  mkdir -p "$WORK/mbot_recorded"
  "$L2T" "$MLOG" "$WORK/mbot_recorded/trajectory.tum" --channel SLAM_POSE
  row_a "the robot's own SLAM_POSE, recorded in the log (baseline)" "$WORK/mbot_recorded"
  seeds_a "localization, default" --localization-only "$MMAP"
  seeds_a "localization, scans as if stamped at the start" --localization-only "$MMAP" --scan-start-offset 0
  seeds_a "full SLAM, config/slam_main_mbot.yaml (mbot_robot.sh)" "${REAL[@]}"
  seeds_a "full SLAM, slam_main default (behind weight 1)"
  seeds_a "full SLAM, behind weight 0.25" --set filter.sensor.behind_weight=0.25
  seeds_a "full SLAM, behind weight 0 (before the fix)" --set filter.sensor.behind_weight=0
  seeds_a "full SLAM, 0.1, scans as if stamped at the start" "${REAL[@]}" --scan-start-offset 0
  seeds_a "full SLAM, 0.1, scan-matching front end" "${REAL[@]}" --set slam.front_end=scan_match
  seeds_a "full SLAM, 0.1, map after 10 cm / 0.1 rad of motion" "${REAL[@]}" --set slam.map_min_trans_m=0.1 --set slam.map_min_rot_rad=0.1
  seeds_a "full SLAM, 0.1, 1000 particles" "${REAL[@]}" --num-particles 1000
  seeds_a "full SLAM, 0.1, loop closure" "${REAL[@]}" --set loop.enabled=true
else
  echo "== (a) skipped: no $MLOG"
fi

ILOG="$SHARED/datasets/intel-corrected.log.gz"
if [[ -f "$ILOG" ]]; then
  echo "== (b) Intel Research Lab (corrected log, synthetic odometry noise) vs the corrected poses"
  # full SLAM, localization on the corrected poses' map and scan-matching SLAM (9 runs each): scripts/intel_noise_benchmark.sh
  BOTLAB_SHARED_DIR="$SHARED" "$ROOT/scripts/intel_noise_benchmark.sh" "$BUILD" "$WORK/intel_noise"
else
  echo "== (b) skipped: no $ILOG"
fi
