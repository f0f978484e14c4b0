#!/usr/bin/env bash
# The corrected Intel Research Lab log (../shared/datasets/intel-corrected.log.gz, CARMEN)
# imported with carmen2lcm --odometry-noise at three noise levels x three seeds, scored against its corrected
# poses (TRUE_POSE) with slam_eval (absolute trajectory error after aligning the start), each result
# next to the same log's odometry error. Every run uses slam_main's defaults:
#  (1) full SLAM (the particle-filter front end); target: RMSE at least 5x smaller than odometry's;
#  (2) Monte Carlo localization (slam_main --localization-only, from the known start pose) in the map built
#      from the corrected poses (slam_main --mapping-only --pose-channel TRUE_POSE); target: mean position
#      error <= 10 cm;
#  (3) full SLAM with the scan-matching front end (slam.front_end=scan_match), for comparison.
# Usage: scripts/intel_noise_benchmark.sh [BUILD_DIR (default build)] [WORK_DIR (default out/intel_noise)]
#        INTEL_PARTS="2" runs only the parts listed (default "1 2 3").
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build}" && pwd)"
WORK="${2:-$ROOT/out/intel_noise}"
SHARED="${BOTLAB_SHARED_DIR:-$(dirname "$ROOT")/shared}"
[[ -d "$SHARED" ]] || SHARED=/work/shared
ILOG="$SHARED/datasets/intel-corrected.log.gz"
[[ -f "$ILOG" ]] || { echo "intel_noise_benchmark: $ILOG not found" >&2; exit 1; }
SLAM="$BUILD/bin/slam_main"
EVAL="$BUILD/bin/slam_eval"
C2L="$BUILD/bin/carmen2lcm"
L2T="$BUILD/bin/log2tum"
for t in "$SLAM" "$EVAL" "$C2L" "$L2T"; do
  [[ -x "$t" ]] || { echo "intel_noise_benchmark: $t is not built" >&2; exit 1; }
done
mkdir -p "$WORK"
PARTS=" ${INTEL_PARTS:-1 2 3} "
part() { [[ "$PARTS" == *" $1 "* ]]; }

# Noise levels: carmen2lcm --odometry-noise A1,A2,A3,A4 (PR table 5.6) plus its default drift (1% scale,
# 0.005 rad/m heading bias). The Intel moves 0.55 m / 0.31 rad between scans, so even "low" gives
# step errors of 0.1 m / 6 deg (median) and "high" 0.24 m / 12 deg, up to 1.7 m / 98 deg.
# How these compare with the real robot: scripts/intel_odometry_noise.py fits the alphas to the raw Intel
# odometry (the scan-matching SLAM trajectory on the raw bag as truth) and gives 0.0025,0.0049,0.0273,0.0027: its
# heading noise per metre (alpha2) is half of "low"'s and a tenth of "high"'s. "real" is that fit; "high"
# is a stress level ten times noisier in heading than the robot was.
LEVELS=(low:0.01,0.01,0.01,0.01 real:0.0025,0.0049,0.0273,0.0027 high:0.05,0.05,0.05,0.05)
SEEDS=(1 2 3)

# Outputs kept small: no particle or periodic map messages in the output logs.
QUIET=(--set map.every_n_scans=0 --set particles_every_n_scans=0 --no-progress -q)

# score LABEL DIR LOG TARGET [SLAM_EVAL FLAGS]: one table row from slam_eval --json; TARGET is "ratio" or "mean10".
score() {
  "$EVAL" "$2" --log "$3" --json "${@:5}" > "$2/eval.json"
  python3 - "$1" "$2/eval.json" "$4" <<'PY'
import json, sys
label, path, target = sys.argv[1], sys.argv[2], sys.argv[3]
j = json.load(open(path)); t = j["trajectory"]; o = j["odometry"]
ratio = o["rmse_m"] / max(t["rmse_m"], 1e-9)
ok = ratio >= 5 if target == "ratio" else t["mean_m"] <= 0.10
print("%-30s mean %7.3f  RMSE %7.3f  max %7.3f m  hdg %6.2f deg | odometry RMSE %7.2f m | odom/est x%6.1f | %s"
      % (label, t["mean_m"], t["rmse_m"], t["max_m"], t["mean_heading_deg"], o["rmse_m"], ratio,
         "met" if ok else "NOT met"))
PY
}

"$C2L" "$ILOG" "$WORK/clean.log" > /dev/null 2>&1
for LEVEL in "${LEVELS[@]}"; do
  for SEED in "${SEEDS[@]}"; do
    N="${LEVEL%%:*}_$SEED"
    "$C2L" --odometry-noise "${LEVEL#*:}" --seed "$SEED" "$ILOG" "$WORK/$N.log" > /dev/null 2>&1
  done
done

if part 1; then
echo "== (1) slam_main (defaults: the particle-filter front end) on the corrected Intel log with synthetic odometry"
echo "   noise, vs the corrected poses (start aligned; target: RMSE at least 5x smaller than odometry's)"
for LEVEL in "${LEVELS[@]}"; do
  for SEED in "${SEEDS[@]}"; do
    N="${LEVEL%%:*}_$SEED"
    "$SLAM" --log "$WORK/$N.log" --out "$WORK/${N}_pf" "${QUIET[@]}"
    score "$N (${LEVEL#*:})" "$WORK/${N}_pf" "$WORK/$N.log" ratio
  done
done
fi

if part 2; then
echo "== (2) localization in the map built from the corrected poses (target: mean <= 10 cm)"
"$SLAM" --mapping-only --pose-channel TRUE_POSE --log "$WORK/clean.log" --out "$WORK/truth_map" \
  --map-width 80 --map-height 80 --map-resolution 0.1 --no-progress -q
"$L2T" "$WORK/clean.log" "$WORK/truth.tum" --channel TRUE_POSE > /dev/null
START="$(head -1 "$WORK/truth.tum" | python3 -c "import sys,math; v=list(map(float,sys.stdin.read().split())); print(v[1],v[2],2*math.atan2(v[6],v[7]))")"
for LEVEL in "${LEVELS[@]}"; do
  for SEED in "${SEEDS[@]}"; do
    N="${LEVEL%%:*}_$SEED"
    # shellcheck disable=SC2086
    "$SLAM" --localization-only "$WORK/truth_map/map.map" --initial-pose $START --log "$WORK/$N.log" \
      --out "$WORK/${N}_loc" "${QUIET[@]}"
    score "$N (${LEVEL#*:})" "$WORK/${N}_loc" "$WORK/$N.log" mean10
  done
done

fi

if part 3; then
  echo "== (3) full SLAM with the scan-matching front end (slam.front_end=scan_match), for comparison (target as in 1)"
  for LEVEL in "${LEVELS[@]}"; do
    for SEED in "${SEEDS[@]}"; do
      N="${LEVEL%%:*}_$SEED"
      # Scored on the final optimised trajectory (what graph SLAM reports).
      "$SLAM" --log "$WORK/$N.log" --out "$WORK/${N}_graph" --set slam.front_end=scan_match "${QUIET[@]}"
      score "$N (${LEVEL#*:})" "$WORK/${N}_graph" "$WORK/$N.log" ratio \
        --trajectory "$WORK/${N}_graph/trajectory_optimized.tum"
    done
  done
fi
