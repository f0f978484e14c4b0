#include <gtest/gtest.h>

#include <random>

#include "slam/map_metrics.hpp"

using namespace botlab;

namespace {
// A 10 x 10 room (5 cm cells, centred): walls on the border, free inside.
OccupancyGrid room(double res = 0.05, int n = 10) {
  OccupancyGrid g(GridGeometry{-0.5 * n * res, -0.5 * n * res, res, n, n});
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) g(x, y) = (x == 0 || y == 0 || x == n - 1 || y == n - 1) ? 100 : -100;
  return g;
}
}  // namespace

TEST(MapMetrics, IdenticalMapsCorrelateFullyAndInvertedOnesNegatively) {
  const OccupancyGrid a = room();
  EXPECT_NEAR(map_correlation(a, a), 1.0, 1e-12);
  OccupancyGrid inv = a;
  for (auto& v : inv.cells()) v = static_cast<int8_t>(-v);
  EXPECT_NEAR(map_correlation(inv, a), -1.0, 1e-12);
  const MapComparison c = compare_maps(inv, a);
  EXPECT_EQ(c.disagreeing, 100);
  EXPECT_NEAR(c.disagreement_share, 1.0, 1e-12);
}

TEST(MapMetrics, CorrelationMatchesTheFormulaOnRandomMaps) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> d(-1, 1);
  OccupancyGrid a(GridGeometry{0, 0, 0.05, 30, 20}), b = a;
  for (std::size_t i = 0; i < a.num_cells(); ++i) {
    a.cells()[i] = static_cast<int8_t>(d(rng) * 50);
    b.cells()[i] = static_cast<int8_t>(d(rng) * 50);
  }
  // Direct evaluation of the map correlation (PR section 6.5) over the cells known in both.
  std::vector<double> va, vb;
  for (std::size_t i = 0; i < a.num_cells(); ++i) {
    if (a.cells()[i] == 0 || b.cells()[i] == 0) continue;
    va.push_back(a.cells()[i] > 0);
    vb.push_back(b.cells()[i] > 0);
  }
  double m = 0;
  for (std::size_t i = 0; i < va.size(); ++i) m += va[i] + vb[i];
  m /= 2.0 * va.size();
  double num = 0, da = 0, db = 0;
  for (std::size_t i = 0; i < va.size(); ++i) {
    num += (va[i] - m) * (vb[i] - m);
    da += (va[i] - m) * (va[i] - m);
    db += (vb[i] - m) * (vb[i] - m);
  }
  int64_t n = 0;
  EXPECT_NEAR(map_correlation(a, b, &n), num / std::sqrt(da * db), 1e-12);
  EXPECT_EQ(n, static_cast<int64_t>(va.size()));
}

TEST(MapMetrics, UnknownCellsAreLeftOutAndDegenerateCasesAreDefined) {
  const OccupancyGrid a = room();
  OccupancyGrid unknown(a.geometry());
  int64_t n = -1;
  EXPECT_EQ(map_correlation(unknown, a, &n), 0.0);
  EXPECT_EQ(n, 0);
  OccupancyGrid free_only = a;
  for (auto& v : free_only.cells()) v = v > 0 ? 0 : v;  // only the free inside known
  EXPECT_EQ(map_correlation(free_only, a), 1.0);        // agree everywhere they both know
}

TEST(MapMetrics, DifferentGridsAreComparedInWorldCoordinates) {
  // The same room at 10 cm cells, each covering 2 x 2 cells of a 5 cm map.
  OccupancyGrid coarse(GridGeometry{-0.5, -0.5, 0.1, 10, 10});
  OccupancyGrid fine(GridGeometry{-0.5, -0.5, 0.05, 20, 20});
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) fine(x, y) = (x < 2 || y < 2 || x >= 18 || y >= 18) ? 100 : -100;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) coarse(x, y) = (x < 1 || y < 1 || x >= 9 || y >= 9) ? 100 : -100;
  EXPECT_NEAR(map_correlation(coarse, fine), 1.0, 1e-12);
  EXPECT_NEAR(map_correlation(fine, coarse), 1.0, 1e-12);
  // Shifted by one fine cell: the fine map's cells no longer line up with the walls everywhere.
  OccupancyGrid shifted(GridGeometry{-0.45, -0.5, 0.1, 10, 10});
  shifted.cells() = coarse.cells();
  EXPECT_LT(map_correlation(shifted, fine), 0.9);
}

TEST(MapMetrics, CoverageCountsOnlyTheReachableFreeSpace) {
  // Truth: a room with a closed-off pocket (free cells behind a wall, not reachable from the start).
  OccupancyGrid truth = room(0.05, 12);
  for (int y = 1; y < 11; ++y) truth(8, y) = 100;  // wall at column 8; columns 9-10 are the pocket
  MapCompareParams p;  // start at (0, 0): cell (6, 6)
  const auto mask = reachable_free_cells(truth, p);
  int reachable = 0;
  for (auto m : mask) reachable += m;
  EXPECT_EQ(reachable, 7 * 10);  // columns 1-7, rows 1-10
  OccupancyGrid built(truth.geometry());
  for (int y = 1; y < 11; ++y)
    for (int x = 1; x < 5; ++x) built(x, y) = -20;  // knows 4 of the 7 reachable columns as free
  for (int y = 1; y < 11; ++y) built(9, y) = -20;   // the pocket does not count
  int64_t n = 0, k = 0;
  EXPECT_NEAR(coverage(built, truth, p, &n, &k), 40.0 / 70.0, 1e-12);
  EXPECT_EQ(n, 70);
  EXPECT_EQ(k, 40);
  // A start inside a wall is moved to the nearest free cell; none near: coverage 0.
  p.start_x = -0.3;  // cell 0: a wall
  EXPECT_EQ(compare_maps(built, truth, p).reachable_free, 70);
  p.start_x = 5.0;
  EXPECT_FALSE(compare_maps(built, truth, p).start_found);
}
