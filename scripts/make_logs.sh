#!/usr/bin/env bash
# Makes the simulator's shipped data with fixed seeds: the ground-truth map of every world in
# data/worlds/ (NAME.world -> NAME.map), and the three logs of the assignment with their maps:
#   data/convex_10mx10m_5cm.log        convex arena, robot stationary (30 s)
#   data/drive_square_10mx10m_5cm.log  convex arena, three laps of a 1 m square (~70 s)
#   data/obstacle_10mx10m_5cm.log      obstacle arena, a circuit around the boxes (~77 s)
# Channels: LIDAR, SLAM_POSE (true pose at each scan's end, the scan's utime), ODOMETRY, TRUE_POSE,
# MBOT_ENCODERS, MBOT_MOTOR_COMMAND, MBOT_TIMESYNC. The outputs are deterministic: running this again
# rewrites byte-identical files.
# Usage: scripts/make_logs.sh [BUILD_DIR]   (default build/; builds mbot_sim there if needed)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
if [ ! -f "$build/CMakeCache.txt" ]; then
  gen=()
  command -v ninja >/dev/null 2>&1 && gen=(-G Ninja)
  cmake -S . -B "$build" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target mbot_sim >/dev/null
sim="$build/bin/mbot_sim"

for w in data/worlds/*.world; do
  "$sim" --world "$w" --write-map "${w%.world}.map"
done

make_log() {  # world route seed name
  "$sim" --world "data/worlds/$1.world" --drive "data/worlds/$2.route" --seed "$3" --out "data/$4.log"
  cp "data/worlds/$1.map" "data/$4.map"
}
make_log convex stationary 101 convex_10mx10m_5cm
make_log convex drive_square 202 drive_square_10mx10m_5cm
make_log obstacle obstacle_circuit 303 obstacle_10mx10m_5cm
ls -l data/*.log
