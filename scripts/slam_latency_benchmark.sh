#!/usr/bin/env bash
# slam_main's live per-scan latency (LIDAR published -> its SLAM_POSE received) on a shipped simulator
# log replayed at real time, for full SLAM, --mapping-only and the scan-matching front end, next to LCM
# alone; prints the table of bin/slam_latency_benchmark. Builds nothing (build the target first).
# Usage: scripts/slam_latency_benchmark.sh [URL (default udpm://239.255.76.67:7667?ttl=0)] [benchmark flags...]
#        e.g. scripts/slam_latency_benchmark.sh 'udpm://239.255.76.67:7921?ttl=0' --seconds 30
#        BUILD_DIR (default build) selects the build; run it niced on a shared machine.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
url="udpm://239.255.76.67:7667?ttl=0"
if [[ $# -gt 0 && "$1" != -* ]]; then url="$1"; shift; fi
# Replayed traffic must not leave the machine.
[[ "$url" != udpm://* || "$url" =~ [?\&]ttl=0(\&|$) ]] || { echo "slam_latency_benchmark: $url: use ttl=0" >&2; exit 2; }
bench="$build/bin/slam_latency_benchmark"
for t in slam_latency_benchmark slam_main; do
  [[ -x "$build/bin/$t" ]] || { echo "slam_latency_benchmark: $build/bin/$t missing (build it first)" >&2; exit 1; }
done
# The benchmark's default log: data/drive_square_10mx10m_5cm.log (--log FILE for another).
exec "$bench" --url "$url" "$@"
