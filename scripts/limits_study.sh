#!/usr/bin/env bash
# Limits study: the maze explored with full SLAM under growing odometry error, until the map
# breaks. For each scale k of the simulator's systematic odometry error (scale_odometry_error: 0 = perfect
# calibration, 1 = the defaults: wheel radii +-0.1 %, wheelbase +1 %) and a matching slip, runs explore_bench
# and keeps its map and trajectories (out/limits/WORLD/kK); then draws out/figures/explore_limits_WORLD.png (maps with the SLAM trajectory
# in blue, truth in red, one panel per k) and prints a table.
#   scripts/limits_study.sh [--build DIR] [--world W] [--scales "0 1 4 8 16 32 64"] [--out DIR]
set -eu
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${BOTLAB_BUILD:-$here/build}"; world="$here/data/worlds/maze.world"; scales="0 1 4 8 16 32 64"
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --world) world="$2"; shift 2 ;;
    --scales) scales="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "limits_study.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
bench="$build/bin/explore_bench"
[ -x "$bench" ] || { echo "limits_study.sh: $bench is not built" >&2; exit 2; }
[ -n "$out" ] || { n=$(basename "$world"); out="$here/out/limits/${n%.*}"; }
mkdir -p "$out" "$here/out/figures"
rm -rf "$out"/k*  # runs of other scales from an earlier study would mix into the figure's table
for k in $scales; do
  d="$out/k$k"
  # slip grows with the calibration error (0.004 at k = 1)
  slip=$(python3 -c "print(0.004 * $k)")
  "$bench" "$world" --odometry-error-scale "$k" --set sim.odometry.slip_sigma="$slip" --out "$d" --json "$d/result.json" -q || true
done
name=$(basename "$world"); name=${name%.*}
"$here/scripts/python.sh" "$here/scripts/plot_explore.py" limits --out "$here/out/figures/explore_limits_$name.png" --truth-world "$world" \
  $(for k in $scales; do echo "$out/k$k"; done)
