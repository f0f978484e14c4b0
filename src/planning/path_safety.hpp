#pragma once
// An independent check of a finished path, for astar_test and the tests: samples every segment densely
// (by default every 1/20 of a cell, plus every waypoint) and checks that each sample's cell is inside the
// map and farther than the robot radius from the nearest obstacle (is_clear, botlab's model).
#include <string>
#include <vector>

#include "common/pose.hpp"
#include "planning/obstacle_distance_grid.hpp"

namespace botlab {

struct PathSafety {
  bool safe = true;
  double min_clearance_m = 1e300;  // the smallest obstacle distance met along the path
  std::size_t samples = 0;
  std::string problem;             // what failed first, and where
};

PathSafety check_path_safety(const std::vector<Pose2D>& path, const ObstacleDistanceGrid& distances,
                             double robot_radius_m, double step_cells = 0.05);

}  // namespace botlab
