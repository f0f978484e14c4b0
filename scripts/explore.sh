#!/usr/bin/env bash
# The exploration loop as separate LCM processes:
#   mbot_sim (live) + slam_main + motion_planner --explore + motion_controller + lcm-logger,
# on a private URL udpm://239.255.76.67:PORT?ttl=0 (never leaves the host). Waits until the planner reports
# COMPLETE or FAILED (it exits then: --exit-when-done) or a timeout, ends every process it started by pid,
# and prints the Challenge's criteria computed from the recorded log (explore_score).
#
#   scripts/explore.sh WORLD [--port P] [--speed S] [--timeout S] [--out DIR] [--build DIR] [--truth-poses]
#                            [--seed N]
# WORLD: a .world or .map file. --truth-poses: slam_main --mapping-only --pose-channel TRUE_POSE (a perfect
# localizer) instead of full SLAM. Env: EXPLORE_PORT (default 7781), BOTLAB_BUILD (default <repo>/build).
# Exit code: 0 = COMPLETE, 1 = FAILED / timeout, 2 = bad usage or a process failed to start.
set -u
here="$(cd "$(dirname "$0")/.." && pwd)"
world=""; port="${EXPLORE_PORT:-7781}"; speed=3; timeout=300; out=""; build="${BOTLAB_BUILD:-$here/build}"
truth_poses=0; seed=1
while [ $# -gt 0 ]; do
  case "$1" in
    --port) port="$2"; shift 2 ;;
    --speed) speed="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --truth-poses) truth_poses=1; shift ;;
    -h|--help) sed -n 2,14p "$0"; exit 0 ;;
    -*) echo "explore.sh: unknown flag $1" >&2; exit 2 ;;
    *) world="$1"; shift ;;
  esac
done
[ -n "$world" ] && [ -f "$world" ] || { echo "explore.sh: usage: explore.sh WORLD [flags] (world file missing: '$world')" >&2; exit 2; }
case "$port" in ''|*[!0-9]*) echo "explore.sh: --port must be a number" >&2; exit 2 ;; esac
[ -n "$out" ] || out="$(mktemp -d /tmp/explore.XXXXXX)"
mkdir -p "$out"
url="udpm://239.255.76.67:${port}?ttl=0"
sim="$build/bin/mbot_sim"; slam="$build/bin/slam_main"; planner="$build/bin/motion_planner"
controller="$build/bin/motion_controller"; score="$build/bin/explore_score"
for b in "$sim" "$slam" "$planner" "$controller" "$score" /usr/bin/lcm-logger; do
  [ -x "$b" ] || { echo "explore.sh: $b is not built (scripts/build.sh, or --build DIR)" >&2; exit 2; }
done

pids=()
cleanup() {
  # End what this script started, by pid: SIGTERM first (background jobs of a script ignore SIGINT; the
  # tools stop cleanly on SIGTERM, lcm-logger flushing its file), then SIGKILL for any still alive after 3 s.
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for _ in $(seq 1 30); do
    alive=0; for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && break; sleep 0.1
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  pids=()
}
trap 'cleanup; exit 1' INT TERM
wait_ready() {  # FILE PATTERN PID NAME: until the program says it has subscribed (at most 20 s)
  for _ in $(seq 1 200); do
    grep -q "$2" "$1" 2>/dev/null && return 0
    kill -0 "$3" 2>/dev/null || break
    sleep 0.1
  done
  echo "explore.sh: $4 did not start (see $1)" >&2; cleanup; exit 2
}

"$sim" --world "$world" --write-map "$out/truth.map" --duration 0.001 --lcm-url "$url" >/dev/null 2>&1 || true
[ -f "$out/truth.map" ] || { echo "explore.sh: mbot_sim could not write the truth map of $world" >&2; exit 2; }

/usr/bin/lcm-logger -f --lcm-url="$url" "$out/run.log" >"$out/logger.txt" 2>&1 & pids+=($!)
wait_ready "$out/logger.txt" "Opening log file" $! lcm-logger
if [ $truth_poses = 1 ]; then
  echo "explore.sh: slam_main --mapping-only on TRUE_POSE (perfect localization)"
  "$slam" --mapping-only --pose-channel TRUE_POSE --lcm-url "$url" >"$out/slam.txt" 2>&1 & pids+=($!)
else
  "$slam" --lcm-url "$url" --seed "$seed" >"$out/slam.txt" 2>&1 & pids+=($!)
fi
slam_pid=$!
"$planner" --explore --exit-when-done --lcm-url "$url" >"$out/planner.txt" 2>&1 & planner_pid=$!; pids+=($planner_pid)
# The simulator stamps each scan at its END and SLAM_POSE carries the scan's utime: no pose time offset.
"$controller" --lcm-url "$url" --pose-time-offset 0 --verbose >"$out/controller.txt" 2>&1 & pids+=($!)
controller_pid=$!
# The simulator starts only once every subscriber has said it listens, so no scan goes unheard.
wait_ready "$out/slam.txt" "Ctrl-C to stop" $slam_pid slam_main
wait_ready "$out/planner.txt" "Ctrl-C to stop" $planner_pid motion_planner
wait_ready "$out/controller.txt" "motion_controller: .* on " $controller_pid motion_controller
"$sim" --world "$world" --speed "$speed" --seed "$seed" --lcm-url "$url" >"$out/sim.txt" 2>&1 & sim_pid=$!; pids+=($sim_pid)
echo "explore.sh: $world on $url at ${speed}x; logs in $out"

t0=$(date +%s); rc_planner=""
while :; do
  if ! kill -0 "$planner_pid" 2>/dev/null; then wait "$planner_pid"; rc_planner=$?; break; fi
  if ! kill -0 "$sim_pid" 2>/dev/null; then echo "explore.sh: mbot_sim exited early (see $out/sim.txt)" >&2; break; fi
  if [ $(( $(date +%s) - t0 )) -ge "$timeout" ]; then echo "explore.sh: timeout after ${timeout} s" >&2; break; fi
  sleep 0.5
done
sleep 0.5   # the logger takes the last messages
cleanup
collisions=$(grep -c "collision at" "$out/sim.txt" 2>/dev/null || true)
"$score" "$out/run.log" "$out/truth.map" --collisions "${collisions:-0}" --json "$out/result.json"
case "$rc_planner" in
  0) echo "explore.sh: COMPLETE"; exit 0 ;;
  3) echo "explore.sh: FAILED ($(grep -m1 'FAILED' "$out/planner.txt"))"; exit 1 ;;
  *) echo "explore.sh: did not finish"; exit 1 ;;
esac
