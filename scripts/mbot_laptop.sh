#!/usr/bin/env bash
# Laptop side of the Mbot setup: motion_planner (exploration by default) and the botgui viewer.
# The robot runs scripts/mbot_robot.sh.
#
#   scripts/mbot_laptop.sh [--lcm-url URL] [--build DIR] [--goal-mode] [--no-gui]
#
# --lcm-url: default udpm://239.255.76.67:7667?ttl=0 (this host only); on one network with the robot pass
#   a URL whose ttl is 1 on both sides (see the README). --goal-mode: motion_planner plans to goals clicked in botgui
#   instead of exploring. --no-gui: no viewer (e.g. over ssh).
set -u
here="$(cd "$(dirname "$0")/.." && pwd)"
url="udpm://239.255.76.67:7667?ttl=0"; build="${BOTLAB_BUILD:-$here/build}"; explore=(--explore); gui=1
while [ $# -gt 0 ]; do
  case "$1" in
    --lcm-url) url="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --goal-mode) explore=(); shift ;;
    --no-gui) gui=0; shift ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    *) echo "mbot_laptop.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
export LCM_DEFAULT_URL="$url"
pids=()
stop() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done; }
trap 'stop; exit 0' INT TERM
"$build/bin/motion_planner" "${explore[@]}" --lcm-url "$url" & pids+=($!)
if [ $gui = 1 ]; then "$build/bin/botgui" --lcm-url "$url" & pids+=($!); fi
echo "mbot_laptop.sh: motion_planner ${explore[*]} $( [ $gui = 1 ] && echo '+ botgui') on $url; Ctrl-C to stop"
wait
