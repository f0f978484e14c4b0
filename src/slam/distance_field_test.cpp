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

TEST(DistanceField, NearestNamesTheClosestObstacleCellWithinMaxDistance) {
  OccupancyGrid g(GridGeometry{0, 0, 0.1, 12, 5});
  g(1, 2) = 100;
  g(10, 2) = 100;
  const auto& geo = g.geometry();
  EXPECT_EQ(DistanceField(g).nearest_obstacle(geo.index(3, 2)), -1);  // not asked for
  const DistanceField d(g, {.max_distance_m = 0.35f, .nearest = true});
  const int left = static_cast<int>(geo.index(1, 2)), right = static_cast<int>(geo.index(10, 2));
  EXPECT_EQ(d.nearest_obstacle(geo.index(1, 2)), left);  // an obstacle is its own nearest
  EXPECT_EQ(d.nearest_obstacle(geo.index(3, 3)), left);
  EXPECT_EQ(d.nearest_obstacle(geo.index(8, 0)), right);
  EXPECT_EQ(d.nearest_obstacle(geo.index(6, 2)), -1);  // 0.5 m and 0.4 m away: beyond max_distance
}

// Sites off the cell centres decide: two obstacle cells side by side, the left one's site in its top right
// corner and the right one's at its bottom, so a cell above the right one is nearer to the left site.
TEST(DistanceField, NearestFollowsTheSitesWhenGiven) {
  OccupancyGrid g(GridGeometry{0, 0, 0.1, 9, 9});
  g(3, 4) = 100;
  g(4, 4) = 100;
  const auto& geo = g.geometry();
  std::vector<float> sites(2 * geo.num_cells(), 0.0f);
  sites[2 * geo.index(3, 4)] = 0.399f, sites[2 * geo.index(3, 4) + 1] = 0.499f;
  sites[2 * geo.index(4, 4)] = 0.45f, sites[2 * geo.index(4, 4) + 1] = 0.401f;
  const DistanceField by_centre(g, {.nearest = true});
  const DistanceField by_site(g, {.nearest = true}, &sites);
  const int left = static_cast<int>(geo.index(3, 4)), right = static_cast<int>(geo.index(4, 4));
  EXPECT_EQ(by_centre.nearest_obstacle(geo.index(4, 8)), right);
  EXPECT_EQ(by_site.nearest_obstacle(geo.index(4, 8)), left);  // 0.355 m against 0.449 m
  EXPECT_EQ(by_site.nearest_obstacle(geo.index(8, 4)), right);
  EXPECT_FLOAT_EQ(by_site(4, 8), by_centre(4, 8));  // the distances stay those of the cell centres
}

TEST(DistanceField, NearestObstacleLiesAtTheCellsDistanceOnRandomGrids) {
  std::mt19937 rng(11);
  int cells = 0, exact = 0;
  for (int trial = 0; trial < 5; ++trial) {
    OccupancyGrid g(GridGeometry{0, 0, 0.1, 37, 29});
    std::bernoulli_distribution occ(0.03);
    for (auto& c : g.cells()) c = occ(rng) ? 50 : -20;
    const DistanceField d(g, {.nearest = true});
    const auto& geo = g.geometry();
    for (int y = 0; y < geo.height; ++y) {
      for (int x = 0; x < geo.width; ++x) {
        const int k = d.nearest_obstacle(geo.index(x, y));
        ASSERT_GE(k, 0);
        ASSERT_GT(g.at_index(k), 0);
        const double dk = 0.1 * std::hypot(x - k % geo.width, y - k / geo.width);
        // Vector propagation is exact but for rare cells, and then off by a fraction of a cell.
        EXPECT_LE(dk, d(x, y) + 0.05) << "cell " << x << "," << y;
        ++cells;
        exact += std::fabs(dk - d(x, y)) < 1e-5;
      }
    }
  }
  EXPECT_GE(exact, 0.99 * cells);
}
