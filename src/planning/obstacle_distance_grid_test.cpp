#include "planning/obstacle_distance_grid.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "planning/planning_test_grids.hpp"

namespace botlab {
namespace {

using namespace test;

// Brute force: distance from cell (x, y) to the nearest obstacle cell centre.
double brute_distance(const OccupancyGrid& g, int x, int y, bool unknown_is_obstacle) {
  double best = 1e9;
  for (int oy = 0; oy < g.height(); ++oy)
    for (int ox = 0; ox < g.width(); ++ox) {
      const int8_t v = g(ox, oy);
      if (v > 0 || (unknown_is_obstacle && v == 0))
        best = std::min(best, std::hypot(ox - x, oy - y) * g.meters_per_cell());
    }
  return best;
}

TEST(ObstacleDistanceGrid, MatchesBruteForceOnRandomGrids) {
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    OccupancyGrid g = random_grid(23, 17, 0.05, 2, 4, seed);
    g(3, 3) = kUnknownCell;
    for (bool unknown : {false, true}) {
      ObstacleDistanceGrid d(ObstacleDistanceParams{.occupied_threshold = 0, .unknown_is_obstacle = unknown});
      ASSERT_TRUE(d.update(g));
      for (int y = 0; y < g.height(); ++y)
        for (int x = 0; x < g.width(); ++x)
          ASSERT_NEAR(d(x, y), brute_distance(g, x, y, unknown), 1e-5) << "seed " << seed << " cell " << x << "," << y;
    }
  }
}

TEST(ObstacleDistanceGrid, RecomputesOnlyWhenObstaclesChange) {
  OccupancyGrid g = free_grid(20, 10);
  g(5, 5) = kOccCell;
  ObstacleDistanceGrid d;
  EXPECT_TRUE(d.update(g));
  EXPECT_EQ(d.version(), 1u);
  EXPECT_FALSE(d.update(g));  // the same map
  g(1, 1) = -20;              // free stays free: no new obstacle
  EXPECT_FALSE(d.update(g));
  EXPECT_EQ(d.version(), 1u);
  g(9, 5) = 50;  // a new obstacle
  EXPECT_TRUE(d.update(g));
  EXPECT_EQ(d.version(), 2u);
  EXPECT_NEAR(d(9, 6), 0.05, 1e-6);
  g(9, 5) = kFreeCell;  // removed again
  EXPECT_TRUE(d.update(g));
  EXPECT_NEAR(d(9, 6), std::hypot(4, 1) * 0.05, 1e-6);
  // An unknown cell is an obstacle by default, so turning a free cell unknown changes the distances.
  g(15, 2) = kUnknownCell;
  EXPECT_TRUE(d.update(g));
  EXPECT_NEAR(d(15, 3), 0.05, 1e-6);
  // New parameters force a recomputation even for the same map.
  d.set_params(ObstacleDistanceParams{.occupied_threshold = 0, .unknown_is_obstacle = false});
  EXPECT_TRUE(d.update(g));
  EXPECT_GT(d(15, 3), 0.05);
  EXPECT_FALSE(d.update(g));
  // A new geometry too.
  OccupancyGrid bigger = free_grid(21, 10);
  EXPECT_TRUE(d.update(bigger));
  EXPECT_EQ(d.geometry().width, 21);
}

TEST(ObstacleDistanceGrid, ClearnessTieIsACollision) {
  // An obstacle exactly at the radius (2 cells of 5 cm, in float) is not clear: botlab's model.
  EXPECT_FALSE(is_clear(2 * 0.05f, 0.1));
  EXPECT_TRUE(is_clear(0.1001, 0.1));
  EXPECT_FALSE(is_clear(0.0, 0.0));
  EXPECT_TRUE(is_clear(0.05, 0.0));
}

}  // namespace
}  // namespace botlab
