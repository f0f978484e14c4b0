#!/usr/bin/env bash
# The soak run (issue 9, item 5): the simulator with MCL and mapping for 30 simulated minutes in the
# obstacle arena, driving the obstacle circuit over and over. Prints the localization error per minute
# and the peak memory (VmHWM) at minutes 5 and 30; writes soak.json to the build directory.
# Usage: scripts/soak.sh [BUILD_DIR] [MINUTES]      (defaults: build, 30)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build}
minutes=${2:-30}
if [ ! -f "$dir/CMakeCache.txt" ]; then
  bash scripts/build.sh "$dir"
else
  cmake --build "$dir" --target soak
fi
exe=$(find "$dir" -name soak -type f -perm -u+x | head -n 1)
[ -n "$exe" ] || { echo "soak.sh: no soak executable under $dir" >&2; exit 1; }
"$exe" --minutes "$minutes" --memory-at 5 --memory-at "$minutes" --json "$dir/soak.json"
