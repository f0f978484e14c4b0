#!/usr/bin/env bash
# All the SLAM figures into out/figures with an index page, rerunnable:
#   for each shipped log (data/*_10mx10m_5cm.log): full SLAM (slam_main, seed 1, default particles),
#   scored by slam_eval; the final map with the estimated trajectory in blue and the truth in red
#   (botgui --png, or scripts/slam_plots.py map when botgui is not built); the position and heading
#   error against time (one point per scan); the same for localization-only on the log's .map;
#   for obstacle_10mx10m_5cm.log a video of the map growing with the robot and the particles
#   (botgui --video); and scripts/figures_mapping.py's mapping figures.
# Usage: scripts/figures.sh [BUILD_DIR (default build)] [OUT_DIR (default out/figures)]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build}" && pwd)"
OUT="${2:-$ROOT/out/figures}"
mkdir -p "$OUT/runs"
OUT="$(cd "$OUT" && pwd)"
SLAM="$BUILD/bin/slam_main"
EVAL="$BUILD/bin/slam_eval"
for t in "$SLAM" "$EVAL"; do [[ -x "$t" ]] || { echo "figures.sh: $t is not built (scripts/build.sh)" >&2; exit 1; }; done
BOTGUI=""
[[ -x "$BUILD/bin/botgui" ]] && BOTGUI="$BUILD/bin/botgui"
PLOT="$ROOT/scripts/python.sh $ROOT/scripts/slam_plots.py"
INDEX="$OUT/index.md"

# Progress on stderr: each step as it starts, numbered out of the whole, with the time so far (the runs,
# the video and the mapping figures take minutes together).
LOGS=("$ROOT"/data/*_10mx10m_5cm.log)
STEPS=0
for LOG in "${LOGS[@]}"; do
  STEPS=$((STEPS + 1))
  [[ -f "${LOG%.log}.map" ]] && STEPS=$((STEPS + 1))
done
[[ -n "$BOTGUI" && -f "$ROOT/data/obstacle_10mx10m_5cm.log" ]] && STEPS=$((STEPS + 1))
STEPS=$((STEPS + 1))
STEP=0
step() {
  STEP=$((STEP + 1))
  printf 'figures.sh [%d/%d] %3d s: %s\n' "$STEP" "$STEPS" "$SECONDS" "$*" >&2
}

{
  echo "# SLAM figures"
  echo
  echo "Made by \`scripts/figures.sh\` (full SLAM and localization with \`slam_main\`, seed 1, default"
  echo "parameters; errors by \`slam_eval\`: estimate at each scan's end time against TRUE_POSE interpolated"
  echo "to that time, start aligned). Maps: black occupied, white free, grey unknown; estimated trajectory"
  echo "blue, ground truth red."
  echo
} > "$INDEX"

for LOG in "${LOGS[@]}"; do
  NAME="$(basename "$LOG" .log)"
  MAP="$ROOT/data/$NAME.map"
  for MODE in slam localization; do
    RUN="$OUT/runs/${NAME}_$MODE"
    rm -rf "$RUN"
    if [[ $MODE == slam ]]; then
      step "$NAME: full SLAM, its scores, map and error plots"
      "$SLAM" --log "$LOG" --out "$RUN" --seed 1 --no-progress -q
    else
      [[ -f "$MAP" ]] || continue
      step "$NAME: localization on $NAME.map, its scores, map and error plots"
      "$SLAM" --localization-only "$MAP" --log "$LOG" --out "$RUN" --seed 1 --no-progress -q
    fi
    TRUTHMAP=()
    [[ -f "$MAP" ]] && TRUTHMAP=(--truth-map "$MAP")
    "$EVAL" "$RUN" --log "$LOG" "${TRUTHMAP[@]}" > "$RUN/eval.txt"
    "$EVAL" "$RUN" --log "$LOG" "${TRUTHMAP[@]}" --json > "$RUN/eval.json"
    STATS="$(python3 -c "
import json,sys; j=json.load(open('$RUN/eval.json')); t=j['trajectory']; o=j['odometry']
s='RMSE %.2f cm, mean %.2f cm, max %.2f cm, heading mean %.2f deg (odometry: RMSE %.1f cm)' % (100*t['rmse_m'],100*t['mean_m'],100*t['max_m'],t['mean_heading_deg'],100*o['rmse_m'])
if 'map' in j: s+='; map correlation %.3f, coverage %.3f' % (j['map']['correlation'], j['map']['coverage'])
print(s)")"
    LABEL=$([[ $MODE == slam ]] && echo "Full SLAM" || echo "Localization on $NAME.map")
    MAPPNG="$OUT/${NAME}_${MODE}_map.png"
    if [[ -n "$BOTGUI" ]]; then
      "$BOTGUI" --log "$LOG" --log "$RUN/slam.log" --png "$MAPPNG" --quiet
      HOW="botgui --log $NAME.log --log slam.log --png"
    else
      $PLOT map "$RUN/map.map" "$RUN/eval" "$MAPPNG" --title "$NAME: $LABEL"
      HOW="scripts/slam_plots.py map"
    fi
    $PLOT errors "$RUN/eval" "$OUT/${NAME}_${MODE}_errors.png" --title "$NAME ($MODE)"
    {
      echo "## $NAME: $LABEL"
      echo
      echo "$STATS."
      echo
      echo "![$NAME $MODE map]($(basename "$MAPPNG"))"
      echo
      echo "*Final map with the estimated trajectory (blue) and TRUE_POSE (red), drawn by \`$HOW\`.*"
      echo
      echo "![$NAME $MODE errors](${NAME}_${MODE}_errors.png)"
      echo
      echo "*Position and heading error per scan against time (blue), raw odometry for comparison (orange).*"
      echo
    } >> "$INDEX"
  done
done

# The video: obstacle_10mx10m_5cm.log, the map growing with the robot and the particles.
OBST="$ROOT/data/obstacle_10mx10m_5cm.log"
if [[ -n "$BOTGUI" && -f "$OBST" ]]; then
  step "video of full SLAM on obstacle_10mx10m_5cm.log (botgui --video)"
  "$BOTGUI" --log "$OBST" --log "$OUT/runs/obstacle_10mx10m_5cm_slam/slam.log" --video "$OUT/obstacle_slam.mp4" \
    --show particles --quiet
  VID="$(ls "$OUT"/obstacle_slam.* 2>/dev/null | head -1)"
  {
    echo "## Video: full SLAM on obstacle_10mx10m_5cm.log"
    echo
    echo "[$(basename "$VID")]($(basename "$VID")): the map (SLAM_MAP) growing as the robot drives, with the"
    echo "particles (SLAM_PARTICLES), the estimate and the truth; \`botgui --log obstacle_10mx10m_5cm.log"
    echo "--log slam.log --video obstacle_slam.mp4 --show particles\`."
    echo
  } >> "$INDEX"
fi

# The mapping figures in the same folder and index.
step "mapping figures (scripts/figures_mapping.py; its output in $OUT/mapping.txt)"
if "$ROOT/scripts/python.sh" "$ROOT/scripts/figures_mapping.py" --build "$BUILD" --out "$OUT" > "$OUT/mapping.txt" 2>&1; then
  {
    echo "## Mapping with known poses (scripts/figures_mapping.py)"
    echo
    for f in mapping_obstacle mapping_intel mapping_real_drive_square; do
      [[ -f "$OUT/$f.png" ]] || continue
      echo "![$f]($f.png)"
      echo
      echo "*$f: occupancy grid mapping (slam_main --mapping-only) from the log's true poses (red).*"
      echo
    done
  } >> "$INDEX"
else
  echo "figures.sh: figures_mapping.py failed (see $OUT/mapping.txt)" >&2
fi
# Other engineers' pages in the same folder (e.g. the exploration figures).
for page in "$OUT"/*.md; do
  [[ "$page" == "$INDEX" ]] && continue
  echo "See also [$(basename "$page")]($(basename "$page"))." >> "$INDEX"
  echo >> "$INDEX"
done
echo "figures.sh: $(ls "$OUT" | wc -l) entries in $OUT; index $INDEX"
