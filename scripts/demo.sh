#!/usr/bin/env bash
# The main job: full SLAM on a shipped simulator log, then its scores and a picture.
#   bash scripts/demo.sh [LOG] [OUT_DIR]
# Installs what is missing and builds first. Writes OUT_DIR (default out/demo): map.map/png/pgm/yaml,
# slam.log, trajectory.tum, truth.tum, summary.json, eval/ and demo.png (map, SLAM path in blue, truth in red).
set -euo pipefail
cd "$(dirname "$0")/.."
log=${1:-data/obstacle_10mx10m_5cm.log}
out=${2:-out/demo}
truth_map="${log%.log}.map"
bash scripts/setup.sh
# Only what the demo runs (the tests are scripts/test.sh's job). The user sees build.sh's steps (configuring,
# building) and Ninja's [done/total] counter on one line; the whole build output goes to build/demo-build.log.
start=$SECONDS
mkdir -p build
echo "== building slam_main, slam_eval and botgui (a few minutes from a fresh clone; output in build/demo-build.log)"
set +o pipefail
bash scripts/build.sh build slam_main slam_eval botgui 2>&1 | tee build/demo-build.log |
  awk '/^build\.sh:/ { print; fflush(); next }
       match($0, /^\[[0-9]+\/[0-9]+\]/) { printf "\rbuilding %s", substr($0, RSTART, RLENGTH); fflush(); n = 1 }
       END { if (n) print "" }'
rc=${PIPESTATUS[0]}
set -o pipefail
if [ "$rc" -ne 0 ]; then tail -n 40 build/demo-build.log >&2; echo "demo: the build failed (build/demo-build.log)" >&2; exit 1; fi
echo "== built in $((SECONDS - start)) s"
mkdir -p "$out"
echo "== full SLAM on $log"
build/bin/slam_main --log "$log" --out "$out" --no-progress
echo "== evaluation against TRUE_POSE and $truth_map"
eval_args=("$out" --log "$log")
[ -f "$truth_map" ] && eval_args+=(--truth-map "$truth_map")
build/bin/slam_eval "${eval_args[@]}"
build/bin/botgui --log "$log" --log "$out/slam.log" --png "$out/demo.png"
echo "== outputs in $out (demo.png: map, SLAM trajectory in blue, ground truth in red)"
