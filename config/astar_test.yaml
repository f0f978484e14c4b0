# astar_test --config FILE: every key with its value; a key left out keeps its default
astar:
  robot_radius_m: 0.12  # cells at most this far from an obstacle are never entered, m (number)
  obstacle_cost_distance_m: 0.3  # obstacles nearer than this cost extra, m (number)
  obstacle_cost_weight: 1  # extra cost at the robot radius, as a share of the step length (0: off) (number)
  obstacle_cost_exponent: 2  # shape of the extra cost (number)
  unknown_is_blocked: true  # unknown cells are obstacles (true/false)
  occupied_threshold: 0  # a cell is occupied above this log-odds (whole number)
  recover_start: false  # plan from the nearest safe cell when the start is in a margin (true/false)
  start_recovery_radius_m: 0.3  # how far to look for that safe cell, m (number)
