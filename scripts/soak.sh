#!/usr/bin/env bash
# The soak runs: the simulator for 30 simulated minutes in the obstacle arena, driving
# the obstacle circuit over and over, with full SLAM (SlamSystem building its own map, as slam_main runs
# without a mode flag) and with localization (MCL on the true map, plus mapping from the estimates).
# Prints the localization error per minute against the simulator's truth and the peak memory (VmHWM) at
# minutes 5 and 30; writes soak_<mode>.json to the build directory. Exits non-zero when a run misses the
# localization targets (mean <= 3 cm, max <= 10 cm).
# Usage: scripts/soak.sh [BUILD_DIR] [MINUTES] [MODES]     (defaults: build, 30, "slam localization")
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build}
minutes=${2:-30}
modes=${3:-slam localization}
if [ ! -f "$dir/CMakeCache.txt" ]; then
  bash scripts/build.sh "$dir"
else
  cmake --build "$dir" --target soak
fi
exe="$dir/bin/soak"
[ -x "$exe" ] || { echo "soak.sh: no soak executable at $exe" >&2; exit 1; }
status=0
for mode in $modes; do
  "$exe" --mode "$mode" --minutes "$minutes" --memory-at 5 --memory-at "$minutes" --json "$dir/soak_$mode.json" ||
    status=1
done
exit $status
