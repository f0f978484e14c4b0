#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slam/distance_field.hpp"

using namespace botlab;

TEST(DistanceField, SingleObstacleGivesEuclideanDistances) {
  OccupancyGrid g(GridGeometry{0, 0, 0.05, 9, 7});
  g(4, 3) = 100;
  const DistanceField d(g);
  EXPECT_FLOAT_EQ(d(4, 3), 0.0f);
  EXPECT_NEAR(d(5, 3), 0.05, 1e-6);
  EXPECT_NEAR(d(7, 6), 0.05 * std::hypot(3, 3), 1e-5);
  EXPECT_NEAR(d(0, 0), 0.05 * std::hypot(4, 3), 1e-5);
}

TEST(DistanceField, InsideMeasuresFromObstaclesToTheNearestFreeCell) {
  OccupancyGrid g(GridGeometry{0, 0, 0.05, 9, 7});
  for (int y = 1; y <= 5; ++y)
    for (int x = 1; x <= 7; ++x) g(x, y) = 100;  // a 7 x 5 block
  DistanceFieldParams p;
  p.inside = true;
  const DistanceField d(g, p);
  EXPECT_FLOAT_EQ(d(0, 0), 0.0f);  // free
  EXPECT_NEAR(d(1, 3), 0.05, 1e-6);
  EXPECT_NEAR(d(4, 3), 0.15, 1e-6);
  EXPECT_NEAR(d(2, 2), 0.10, 1e-6);
  p.max_distance_m = 0.1f;
  EXPECT_NEAR(DistanceField(g, p)(4, 3), 0.1, 1e-6);  // clamped
}

TEST(DistanceField, MatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    OccupancyGrid g(GridGeometry{0, 0, 0.1, 31, 23});
    std::bernoulli_distribution occ(0.05);
    for (auto& c : g.cells()) c = occ(rng) ? 50 : -20;
    g(0, 0) = 50;
    const DistanceField d(g);
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) {
        double best = 1e9;
        for (int v = 0; v < g.height(); ++v)
          for (int u = 0; u < g.width(); ++u)
            if (g(u, v) > 0) best = std::min(best, std::hypot(u - x, v - y) * 0.1);
        ASSERT_NEAR(d(x, y), best, 1e-4) << x << "," << y;
      }
  }
}

TEST(DistanceField, UnknownAndClamping) {
  OccupancyGrid g(GridGeometry{0, 0, 1.0, 5, 1});
  g(0, 0) = 10;
  g(1, 0) = -10;
  g(2, 0) = -10;
  DistanceFieldParams p;
  p.max_distance_m = 2.5f;
  const DistanceField d(g, p);
  EXPECT_FLOAT_EQ(d(4, 0), 2.5f);
  p.unknown_is_obstacle = true;
  const DistanceField du(g, p);
  EXPECT_FLOAT_EQ(du(3, 0), 0.0f);
  EXPECT_FLOAT_EQ(du(2, 0), 1.0f);
  p.unknown_is_obstacle = false;
  const DistanceField none(OccupancyGrid(GridGeometry{0, 0, 1, 3, 3}), p);
  EXPECT_TRUE(none.empty_of_obstacles());
  EXPECT_FLOAT_EQ(none(1, 1), 2.5f);
}
