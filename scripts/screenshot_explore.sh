#!/usr/bin/env bash
# A screenshot of the botgui window during an exploration run (for the README):
#   scripts/screenshot_explore.sh [OUT.png] [SECONDS] [WORLD]
# Starts Xvfb on a free display, botgui on it, and scripts/explore.sh (simulator, full SLAM, planner, controller)
# on a private ttl=0 URL; takes the window with xwd after SECONDS of the run, then ends what it started by pid.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out=${1:-$here/docs/botgui_explore.png}
secs=${2:-20}
world=${3:-$here/data/worlds/obstacle.world}
build="${BOTLAB_BUILD:-$here/build}"
port="${EXPLORE_PORT:-7787}"
url="udpm://239.255.76.67:${port}?ttl=0"
display=""
for d in $(seq 90 99); do [ -e "/tmp/.X11-unix/X$d" ] || [ -e "/tmp/.X$d-lock" ] || { display=$d; break; }; done
[ -n "$display" ] || { echo "screenshot_explore.sh: no free X display in :90..:99" >&2; exit 1; }
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
Xvfb ":$display" -screen 0 1280x1024x24 -nolisten tcp >/dev/null 2>&1 & pids+=($!)
for _ in $(seq 50); do xdpyinfo -display ":$display" >/dev/null 2>&1 && break; sleep 0.1; done
tmp=$(mktemp -d)
DISPLAY=":$display" XDG_RUNTIME_DIR="$tmp" "$build/bin/botgui" --lcm-url "$url" --width 1000 \
  >"$tmp/botgui.txt" 2>&1 & pids+=($!)
sleep 2
bash "$here/scripts/explore.sh" "$world" --port "$port" --speed 1 --build "$build" --out "$tmp/run" \
  >"$tmp/explore.txt" 2>&1 & pids+=($!)
sleep "$secs"
xwd -silent -display ":$display" -name botgui -out "$tmp/shot.xwd"
"$here/scripts/python.sh" "$here/scripts/xwd2png.py" "$tmp/shot.xwd" "$out"
echo "screenshot_explore.sh: wrote $out"
