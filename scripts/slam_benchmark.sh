#!/usr/bin/env bash
# Full SLAM speed and the accuracy-vs-particles trade, on the shipped driving logs.
# For each particle count and log: RUNS runs (seeds 1..RUNS) of slam_main (full SLAM, offline, one
# thread); prints the medians of ms/scan (time inside the SLAM system: localization + mapping + the
# outputs it records) and of the real-time factor (log duration / that time), and the median RMSE and
# max error against TRUE_POSE (slam_eval, start aligned) and map correlation against data/*.map.
# Usage: scripts/slam_benchmark.sh [BUILD_DIR (default build)] [RUNS (default 3)] [COUNTS (default "100 300 1000 3000")]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build}" && pwd)"
RUNS="${2:-3}"
COUNTS="${3:-100 300 1000 3000}"
SLAM="$BUILD/bin/slam_main"
EVAL="$BUILD/bin/slam_eval"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
printf "%-26s %9s %10s %9s %10s %10s %8s\n" log particles ms/scan RTF "RMSE cm" "max cm" corr
for LOG in "$ROOT/data/obstacle_10mx10m_5cm.log" "$ROOT/data/drive_square_10mx10m_5cm.log"; do
  [[ -f "$LOG" ]] || continue
  NAME="$(basename "$LOG" .log)"
  for N in $COUNTS; do
    for S in $(seq 1 "$RUNS"); do
      D="$TMP/$NAME-$N-$S"
      taskset -c 0 "$SLAM" --log "$LOG" --out "$D" --num-particles "$N" --seed "$S" --no-progress -q
      "$EVAL" "$D" --log "$LOG" --truth-map "$ROOT/data/$NAME.map" --json > "$D/eval.json"
    done
    python3 - "$TMP" "$NAME" "$N" "$RUNS" <<'PY'
import json, statistics as st, sys
tmp, name, n, runs = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
s = [json.load(open(f"{tmp}/{name}-{n}-{i}/summary.json")) for i in range(1, runs + 1)]
e = [json.load(open(f"{tmp}/{name}-{n}-{i}/eval.json")) for i in range(1, runs + 1)]
med = st.median
print("%-26s %9s %10.2f %9.1f %10.2f %10.2f %8.3f" % (name, n, med(x["ms_per_scan"] for x in s),
      med(x["real_time_factor_processing"] for x in s), 100 * med(x["trajectory"]["rmse_m"] for x in e),
      100 * med(x["trajectory"]["max_m"] for x in e), med(x["map"]["correlation"] for x in e)))
PY
  done
done
