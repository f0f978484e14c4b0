#!/usr/bin/env bash
# Robot side of the Mbot setup: sensors and motor driver, slam_main and motion_controller on
# the robot; the laptop runs scripts/mbot_laptop.sh (motion_planner, botgui).
#
#   scripts/mbot_robot.sh [--lcm-url URL] [--build DIR] [--mapping-only] [--map FILE.map] [--pose-time-offset S]
#                         [--slam-config FILE] [--lidar-port DEV] [--lidar-mode scan|express|auto]
#
# --lcm-url: default udpm://239.255.76.67:7667?ttl=0 (this host only). Robot and laptop on ONE network:
#   pass a URL whose ttl is 1 yourself (on both sides; see the README). Across networks
#   use bot-lcm-tunnel (see the README section "Running on the Mbot").
# --map FILE.map: localization only on a known map instead of full SLAM.
# --pose-time-offset: the controller's offset of SLAM_POSE times (default 0.2 s: a real lidar driver stamps
#   the scan's start while SLAM estimates the pose at its end; 0 for drivers that stamp the end, as mbot_sim).
# --slam-config: slam_main's configuration (default config/slam_main_mbot.yaml, the real robot's setting: the
#   Mbot's lidar reads long near walls, so end points behind a mapped wall are scored leniently).
#
# Lidar: this script starts build/bin/rplidar_driver on --lidar-port (default /dev/ttyUSB0, the RPLIDAR A1's
#   USB adapter; --lidar-mode scan|express|auto, default auto) unless LIDAR_DRIVER_CMD gives another command line.
#   rplidar_driver stamps each scan's utime at the revolution's START (per-beam times as the bytes arrived), which
#   is what slam_main assumes by default and what the controller's --pose-time-offset 0.2 expects.
# Motors and odometry: this project has no firmware bridge. Give its command line in MBOT_DRIVER_CMD (botlab's was
#   the mbot firmware's LCM serial bridge): it must publish ODOMETRY (odometry_t), MBOT_ENCODERS, MBOT_TIMESYNC and
#   obey MBOT_MOTOR_COMMAND. Both drivers start first.
set -u
here="$(cd "$(dirname "$0")/.." && pwd)"
url="udpm://239.255.76.67:7667?ttl=0"; build="${BOTLAB_BUILD:-$here/build}"; slam_args=(); offset=0.2
slam_config="$here/config/slam_main_mbot.yaml"
lidar_port=/dev/ttyUSB0; lidar_mode=auto
while [ $# -gt 0 ]; do
  case "$1" in
    --lcm-url) url="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --mapping-only) slam_args+=(--mapping-only); shift ;;
    --map) slam_args+=(--localization-only "$2"); shift 2 ;;
    --pose-time-offset) offset="$2"; shift 2 ;;
    --slam-config) slam_config="$2"; shift 2 ;;
    --lidar-port) lidar_port="$2"; shift 2 ;;
    --lidar-mode) lidar_mode="$2"; shift 2 ;;
    -h|--help) sed -n 2,24p "$0"; exit 0 ;;
    *) echo "mbot_robot.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
export LCM_DEFAULT_URL="$url"
pids=()
stop() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done; }
trap 'stop; exit 0' INT TERM
if [ -n "${LIDAR_DRIVER_CMD:-}" ]; then bash -c "$LIDAR_DRIVER_CMD" & pids+=($!); else
  "$build/bin/rplidar_driver" --port "$lidar_port" --mode "$lidar_mode" --lcm-url "$url" & pids+=($!); fi
if [ -n "${MBOT_DRIVER_CMD:-}" ]; then bash -c "$MBOT_DRIVER_CMD" & pids+=($!); else
  echo "mbot_robot.sh: no motor/odometry driver (set MBOT_DRIVER_CMD): this project ships none" >&2; fi
"$build/bin/slam_main" --lcm-url "$url" --config "$slam_config" "${slam_args[@]}" & pids+=($!)
"$build/bin/motion_controller" --lcm-url "$url" --pose-time-offset "$offset" & pids+=($!)
echo "mbot_robot.sh: slam_main + motion_controller on $url; Ctrl-C to stop"
wait
