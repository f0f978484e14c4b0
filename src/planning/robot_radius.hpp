#pragma once
// The Mbot's planning radius: the one default of AStarParams and FrontierParams, so motion_planner's goal and
// explore modes, explore_bench and astar_test plan for the same robot, and a frontier goal exploration picks is
// a goal the planner accepts.
namespace botlab {

// The Mbot's 0.1 m disc plus most of half a 5 cm cell: a robot on a safe cell keeps clear of wall cells even
// though a wall cell's centre lies up to half a cell from the wall's face.
constexpr double kRobotRadiusM = 0.12;

}  // namespace botlab
