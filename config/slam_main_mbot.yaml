# slam_main on the real Mbot (scripts/mbot_robot.sh): only what differs from config/slam_main.yaml.
# The Mbot's RPLIDAR reads long near walls, so end points land behind walls mapped from earlier scans; they
# are scored leniently instead of as deep as they lie (the simulator's exact lidar wants the symmetric 1).
filter:
  sensor:
    behind_weight: 0.1
