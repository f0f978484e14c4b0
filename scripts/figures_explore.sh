#!/usr/bin/env bash
# Exploration figures: for every world under data/worlds, explore_bench (full SLAM, default
# settings) keeps its run in out/explore/WORLD; then
#   out/figures/explore_WORLD.png    final SLAM map, SLAM trajectory in blue, true trajectory in red (matplotlib)
#   out/figures/explore_WORLD_botgui.png   the viewer's headless rendering of the run's log (when botgui is built)
#   out/figures/explore_VIDEO.mp4    the map growing, rendered by botgui from the run's log (one world)
#   out/figures/explore.md           a Markdown fragment with captions and the results table
#   scripts/figures_explore.sh [--build DIR] [--video-world obstacle] [--slam full|truth]
set -eu
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${BOTLAB_BUILD:-$here/build}"; video_world=obstacle; slam=full
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --video-world) video_world="$2"; shift 2 ;;
    --slam) slam="$2"; shift 2 ;;
    *) echo "figures_explore.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
bench="$build/bin/explore_bench"; botgui="$build/bin/botgui"
[ -x "$bench" ] || { echo "figures_explore.sh: $bench is not built" >&2; exit 2; }
figs="$here/out/figures"; runs="$here/out/explore"
mkdir -p "$figs" "$runs"
md="$figs/explore.md"
{
  echo "## Exploration in simulation (explore_bench, $slam SLAM, default settings)"
  echo
  echo "| world | result | exploration time (s) | coverage | map correlation | (vs reachable truth) | final distance (m) | collisions | driven (m) |"
  echo "|---|---|---|---|---|---|---|---|---|"
} > "$md"
for wf in "$here"/data/worlds/*.world; do
  w=$(basename "$wf" .world)
  d="$runs/$w"
  "$bench" "$wf" --slam "$slam" --out "$d" --json "$d/result.json" -q || true
  "$here/scripts/python.sh" "$here/scripts/plot_explore.py" map "$d" --out "$figs/explore_$w.png" >/dev/null
  if [ -x "$botgui" ]; then "$botgui" --log "$d/run.log" --png "$figs/explore_${w}_botgui.png" >/dev/null 2>&1 || true; fi
  python3 - "$d/result.json" "$w" >> "$md" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); w = sys.argv[2]
state = "COMPLETE" if r["completed"] else r["final_state"]
print(f"| {w} | {state} | {r['exploration_time_s']:.1f} | {r['coverage']:.3f} | {r['correlation']:.3f} | "
      f"{r['correlation_reachable']:.3f} | {r['final_distance_m']:.3f} | {r['collisions']} | {r['distance_driven_m']:.1f} |")
PY
done
{
  echo
  echo "Exploration time: simulated seconds from the first EXPLORATION_STATUS to STATUS_COMPLETE. Coverage: share"
  echo "of the ground truth's reachable free cells the map knows as free. Map correlation: docs/design.md section 7 over"
  echo "all cells known in both maps; in parentheses against the truth with its unreachable free cells (outside"
  echo "the arena) unknown. The worlds' walls are 15 cm thick, so the two agree to within a few thousandths."
  echo
  for wf in "$here"/data/worlds/*.world; do
    w=$(basename "$wf" .world)
    echo "![explore $w](explore_$w.png)"
    echo
    echo "*$w: the final SLAM map, the SLAM trajectory in blue and the true trajectory in red (robot starts and ends at the green dot).*"
    echo
  done
} >> "$md"
if [ -x "$botgui" ]; then
  "$botgui" --log "$runs/$video_world/run.log" --video "$figs/explore_${video_world}.mp4" >/dev/null 2>&1 \
    && { echo "[video: the $video_world map growing](explore_${video_world}.mp4) (botgui --log out/explore/$video_world/run.log --video ...)"; echo; } >> "$md"
fi
# The limits study (scripts/limits_study.sh), when it has been run: its table and figure.
for lw in "$here"/out/limits/*/; do
  [ -d "$lw" ] || continue
  w=$(basename "$lw")
  [ -f "$figs/explore_limits_$w.png" ] || continue
  {
    echo "### Limits: $w with growing odometry error (scripts/limits_study.sh --world data/worlds/$w.world)"
    echo
    echo "| odometry error scale | result | time (s) | coverage | correlation | (reachable) | max SLAM pose error (m) | final distance (m) | collisions |"
    echo "|---|---|---|---|---|---|---|---|---|"
    for k in $(for d in "$lw"k*; do b=$(basename "$d"); echo "${b#k}"; done | sort -g); do
      r="$lw/k$k"
      python3 - "$r/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
state = "COMPLETE" if r["completed"] else r["final_state"]
print(f"| {r['odometry_error_scale']:g} | {state} | {r['exploration_time_s']:.1f} | {r['coverage']:.3f} | "
      f"{r['correlation']:.3f} | {r['correlation_reachable']:.3f} | {r['max_pose_error_m']:.3f} | "
      f"{r['final_distance_m']:.3f} | {r['collisions']} |")
PY
    done
    echo
    echo "![limits $w](explore_limits_$w.png)"
    echo
    echo "*$w explored with the simulator's systematic odometry error scaled by k (and wheel slip 0.004 k): final maps,"
    echo "SLAM trajectory in blue, truth in red.*"
    echo
  } >> "$md"
done
echo "$md"
