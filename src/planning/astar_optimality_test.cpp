// A* against a plain Dijkstra reference on seeded random maps, and properties of every path.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "planning/astar.hpp"
#include "planning/dijkstra_reference.hpp"
#include "planning/path_pruning.hpp"
#include "planning/path_safety.hpp"
#include "planning/planning_test_grids.hpp"

namespace botlab {
namespace {

using namespace test;

struct Query {
  CellIndex s, t;
};

std::vector<Query> random_queries(const OccupancyGrid& g, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(0, g.width() - 1), uy(0, g.height() - 1);
  std::vector<Query> q;
  for (int i = 0; i < n; ++i) q.push_back({{ux(rng), uy(rng)}, {ux(rng), uy(rng)}});
  return q;
}

// Checks the A* length against Dijkstra for every query; returns how many had a path.
int check_against_reference(const OccupancyGrid& g, const AStarParams& p, uint32_t seed, int n_queries) {
  AStarPlanner a(p);
  a.set_map(g);
  const std::vector<uint8_t> mask = brute_force_traversable(g, p.robot_radius_m, p.unknown_is_blocked);
  int found = 0;
  for (const Query& q : random_queries(g, n_queries, seed)) {
    const PlanResult r = a.plan(cx(g, q.s.x), cy(g, q.s.y), cx(g, q.t.x), cy(g, q.t.y));
    const double ref = dijkstra_shortest_length(mask, g.geometry(), q.s, q.t);
    EXPECT_EQ(r.found(), ref >= 0.0) << "seed " << seed << " (" << q.s.x << "," << q.s.y << ") -> (" << q.t.x << ","
                                     << q.t.y << "): " << r.message;
    if (r.found() && ref >= 0.0) {
      ++found;
      if (p.obstacle_cost_weight == 0.0)
        EXPECT_NEAR(r.grid_length_m, ref, 1e-6) << "seed " << seed;
      else
        EXPECT_GE(r.grid_length_m, ref - 1e-6) << "seed " << seed;
    }
  }
  return found;
}

TEST(AStarOptimality, ShortestPathsWithZeroRadiusAndNoObstacleCost) {
  AStarParams p;
  p.robot_radius_m = 0.0;
  p.obstacle_cost_weight = 0.0;
  int found = 0;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    const OccupancyGrid g = random_grid(70, 50, 0.25, 6, 10, seed);
    found += check_against_reference(g, p, 100 + seed, 25);
  }
  EXPECT_GT(found, 50);  // the maps must leave many pairs connected, or the test proves little
}

TEST(AStarOptimality, ShortestPathsWithARadiusAndUnknownCells) {
  AStarParams p;
  p.robot_radius_m = 0.1;
  p.obstacle_cost_weight = 0.0;
  int found = 0;
  for (uint32_t seed = 20; seed <= 27; ++seed) {
    OccupancyGrid g = random_grid(70, 50, 0.01, 12, 8, seed);
    for (int y = 20; y < 24; ++y)
      for (int x = 5; x < 40; ++x) g(x, y) = kUnknownCell;
    p.unknown_is_blocked = seed % 2 == 0;
    found += check_against_reference(g, p, 200 + seed, 25);
  }
  EXPECT_GT(found, 50);
}

TEST(AStarOptimality, ObstacleCostNeverShortensPaths) {
  AStarParams p;  // defaults: 0.1 m, the obstacle cost on
  for (uint32_t seed = 40; seed <= 45; ++seed) check_against_reference(random_grid(60, 60, 0.02, 8, 8, seed), p, seed, 20);
}

// Every path: consecutive cells 8-adjacent, every cell traversable, no cut corner, safe after pruning,
// pruned no longer than the cell path (plus the legs to the exact start and goal).
TEST(AStarProperties, PathsAreConnectedSafeAndNeverCutCorners) {
  for (uint32_t seed = 60; seed <= 67; ++seed) {
    AStarParams p;
    p.robot_radius_m = seed % 2 ? 0.1 : 0.0;
    // Each obstacle cell blocks a disc of the robot radius: fewer of them for the larger robot.
    const OccupancyGrid g = random_grid(64, 48, seed % 2 ? 0.004 : 0.06, 8, 8, seed);
    p.obstacle_cost_weight = seed % 3 ? 1.0 : 0.0;
    AStarPlanner a(p);
    a.set_map(g);
    const std::vector<uint8_t> mask = brute_force_traversable(g, p.robot_radius_m, true);
    auto ok = [&](int x, int y) { return g.contains(x, y) && mask[g.geometry().index(x, y)] != 0; };
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(0.0, g.geometry().width_m()), uy(0.0, g.geometry().height_m());
    int found = 0;
    for (int q = 0; q < 30; ++q) {
      const Pose2D s{ux(rng), uy(rng), 0.0}, t{ux(rng), uy(rng), 0.0};
      const PlanResult r = a.plan(s.x, s.y, t.x, t.y);
      if (!r.found()) continue;
      ++found;
      for (std::size_t i = 0; i < r.cells.size(); ++i) {
        const CellIndex c = r.cells[i];
        ASSERT_TRUE(ok(c.x, c.y)) << "untraversable cell on the path, seed " << seed;
        if (i == 0) continue;
        const int dx = c.x - r.cells[i - 1].x, dy = c.y - r.cells[i - 1].y;
        ASSERT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx || dy));
        if (dx && dy) {
          ASSERT_TRUE(ok(r.cells[i - 1].x + dx, r.cells[i - 1].y)) << "cut corner, seed " << seed;
          ASSERT_TRUE(ok(r.cells[i - 1].x, r.cells[i - 1].y + dy)) << "cut corner, seed " << seed;
        }
      }
      PruneParams prune;
      prune.clearance_m = p.robot_radius_m;
      const std::vector<Pose2D> path = make_path(r, a.distances(), s, t, std::nullopt, prune);
      const PathSafety safety = check_path_safety(path, a.distances(), p.robot_radius_m);
      ASSERT_TRUE(safety.safe) << safety.problem << ", seed " << seed;
      const double legs = std::hypot(s.x - cx(g, r.start_cell.x), s.y - cy(g, r.start_cell.y)) +
                          std::hypot(t.x - cx(g, r.goal_cell.x), t.y - cy(g, r.goal_cell.y));
      EXPECT_LE(path_length(path), r.grid_length_m + legs + 1e-9);
    }
    EXPECT_GT(found, 5) << "seed " << seed;
  }
}

TEST(AStarProperties, NoPathWhenStartOrGoalIsEnclosed) {
  for (uint32_t seed = 80; seed <= 85; ++seed) {
    OccupancyGrid g = random_grid(50, 50, 0.02, 3, 5, seed);
    // A closed box around (10..16, 10..16); its inside is freed.
    for (int i = 8; i <= 18; ++i) g(i, 8) = g(i, 18) = g(8, i) = g(18, i) = kOccCell;
    for (int y = 9; y <= 17; ++y)
      for (int x = 9; x <= 17; ++x) g(x, y) = kFreeCell;
    AStarParams p;
    p.robot_radius_m = 0.0;
    AStarPlanner a(p);
    a.set_map(g);
    const double inside_x = cx(g, 13), inside_y = cy(g, 13);
    for (int x = 25; x < 50; x += 6) {
      if (!a.traversable(x, 35)) continue;
      EXPECT_EQ(a.plan(inside_x, inside_y, cx(g, x), cy(g, 35)).status, PlanStatus::kNoPath);
      EXPECT_EQ(a.plan(cx(g, x), cy(g, 35), inside_x, inside_y).status, PlanStatus::kNoPath);
    }
    EXPECT_TRUE(a.plan(inside_x, inside_y, cx(g, 10), cy(g, 16)).found());  // inside to inside
  }
}

}  // namespace
}  // namespace botlab
