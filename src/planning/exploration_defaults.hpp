#pragma once
// The closed-loop settings shared by `motion_planner --explore` and the in-process harness (src/explore):
// one place, so the live loop and explore_bench run the same planner and exploration parameters.
#include "planning/exploration.hpp"
#include "planning/motion_planner.hpp"
#include "planning/robot_radius.hpp"

namespace botlab {

struct ExploreSettings {
  MotionPlannerParams planner;
  ExplorationParams exploration;
};

// Pruned straight segments keep this much more than the robot radius from walls: a segment pruned at the radius
// grazes wall ends at corners, and full SLAM's pose and map can be a few cm off.
constexpr double kExplorePruneMarginM = 0.04;

// A* and the frontier goals use one robot radius (robot_radius.hpp).
inline ExploreSettings default_explore_settings(double robot_radius_m = kRobotRadiusM) {
  ExploreSettings s;
  s.planner.astar.robot_radius_m = robot_radius_m;
  s.planner.prune_clearance_m = robot_radius_m + kExplorePruneMarginM;
  s.exploration.frontiers.robot_radius_m = robot_radius_m;
  return s;
}

}  // namespace botlab
