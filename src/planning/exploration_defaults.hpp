#pragma once
// The closed-loop settings shared by `motion_planner --explore` and the in-process harness (src/explore):
// one place, so the live loop and explore_bench run the same planner and exploration parameters.
#include "planning/exploration.hpp"
#include "planning/motion_planner.hpp"

namespace botlab {

struct ExploreSettings {
  MotionPlannerParams planner;
  ExplorationParams exploration;
};

// A* and the frontier goals use one robot radius. 0.12 m: the Mbot's 0.1 m disc plus most of half a 5 cm cell,
// so a robot on a safe cell keeps clear of wall cells (0.10 lets the disc touch them; 0.13 closes the
// narrow passages of the figure8 and e_shape worlds once noisy scans thicken their walls, explore_bench).
constexpr double kExploreRobotRadiusM = 0.12;
constexpr double kExplorePruneMarginM = 0.04;

inline ExploreSettings default_explore_settings(double robot_radius_m = kExploreRobotRadiusM) {
  ExploreSettings s;
  s.planner.astar.robot_radius_m = robot_radius_m;
  // Pruned straight segments keep this much more than the radius from walls: a segment pruned at the radius
  // grazes wall ends at corners, and full SLAM's pose and map can be several cm off in the maze
  // (explore_bench maze: 3-7 contacts at wall ends with 7-12 cm pose errors at 0.12 m, none at 0.16 m or
  // 0.20 m; 0.20 m makes e_shape 40 % slower, 0.16 m does not).
  s.planner.prune_clearance_m = robot_radius_m + kExplorePruneMarginM;
  s.exploration.frontiers.robot_radius_m = robot_radius_m;
  return s;
}

}  // namespace botlab
