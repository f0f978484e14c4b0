#include "planning/path_safety.hpp"

#include <gtest/gtest.h>

#include "planning/planning_test_grids.hpp"

namespace botlab {
namespace {

using namespace test;

TEST(PathSafety, FlagsPointsNearObstaclesAndOutsideTheMap) {
  OccupancyGrid g = free_grid(40, 40);
  g(20, 20) = kOccCell;
  ObstacleDistanceGrid d;
  d.update(g);
  // Clear: a straight line far from the obstacle.
  const PathSafety ok = check_path_safety({{0.2, 0.2, 0}, {1.8, 0.2, 0}}, d, 0.1);
  EXPECT_TRUE(ok.safe) << ok.problem;
  EXPECT_GT(ok.samples, 100u);
  // Both waypoints safe, but the segment between them passes next to the obstacle.
  const PathSafety near = check_path_safety({{0.5, 1.025, 0}, {1.5, 1.025, 0}}, d, 0.1);
  EXPECT_FALSE(near.safe);
  EXPECT_NE(near.problem.find("segment 0"), std::string::npos) << near.problem;
  EXPECT_LE(near.min_clearance_m, 0.1 + 1e-6);
  // A waypoint outside the map.
  EXPECT_FALSE(check_path_safety({{0.5, 0.5, 0}, {2.5, 0.5, 0}}, d, 0.1).safe);
  // A single pose is checked too.
  EXPECT_FALSE(check_path_safety({{1.025, 1.025, 0}}, d, 0.1).safe);
  EXPECT_TRUE(check_path_safety({}, d, 0.1).safe);
}

}  // namespace
}  // namespace botlab
