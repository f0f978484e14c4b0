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

// A* and the frontier goals use one robot radius. 0.13 m: the Mbot's 0.1 m disc plus half a 5 cm cell,
// so a robot on a safe cell never overlaps a wall cell (0.10 lets the disc touch wall cells).
constexpr double kExploreRobotRadiusM = 0.13;

inline ExploreSettings default_explore_settings(double robot_radius_m = kExploreRobotRadiusM) {
  ExploreSettings s;
  s.planner.astar.robot_radius_m = robot_radius_m;
  s.exploration.frontiers.robot_radius_m = robot_radius_m;
  return s;
}

}  // namespace botlab
