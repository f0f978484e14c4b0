// Unit tests of the A* planner (astar_test, from astar_test_main.cpp, is botlab's case runner).
#include "planning/astar.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "planning/planning_test_grids.hpp"

namespace botlab {
namespace {

using namespace test;

AStarParams plain(double radius = 0.0) {
  AStarParams p;
  p.robot_radius_m = radius;
  p.obstacle_cost_weight = 0.0;
  return p;
}

TEST(AStar, StraightLineOnAnOpenGrid) {
  const OccupancyGrid g = free_grid(20, 20);
  AStarPlanner a(plain());
  a.set_map(g);
  const PlanResult r = a.plan(cx(g, 2), cy(g, 3), cx(g, 12), cy(g, 3));
  ASSERT_TRUE(r.found()) << r.message;
  ASSERT_EQ(r.cells.size(), 11u);
  for (int i = 0; i <= 10; ++i) EXPECT_EQ(r.cells[i], (CellIndex{2 + i, 3}));
  EXPECT_NEAR(r.grid_length_m, 0.5, 1e-12);
  EXPECT_NEAR(r.cost, 0.5, 1e-12);
  EXPECT_EQ(r.start_cell, (CellIndex{2, 3}));
  EXPECT_EQ(r.goal_cell, (CellIndex{12, 3}));
}

TEST(AStar, DiagonalUsesOctileSteps) {
  const OccupancyGrid g = free_grid(20, 20);
  AStarPlanner a(plain());
  a.set_map(g);
  const PlanResult r = a.plan(cx(g, 1), cy(g, 1), cx(g, 6), cy(g, 9));
  ASSERT_TRUE(r.found());
  EXPECT_NEAR(r.grid_length_m, 0.05 * (5 * std::sqrt(2.0) + 3), 1e-12);
}

TEST(AStar, NeverCutsABlockedCorner) {
  // Only (1, 0) is blocked: (0, 0) -> (1, 1) must go around it through (0, 1).
  const OccupancyGrid g = grid_from_rows({
      "...",
      "...",
      ".#.",
  });
  AStarPlanner a(plain());
  a.set_map(g);
  const PlanResult r = a.plan(cx(g, 0), cy(g, 0), cx(g, 1), cy(g, 1));
  ASSERT_TRUE(r.found());
  ASSERT_EQ(r.cells.size(), 3u);
  EXPECT_EQ(r.cells[1], (CellIndex{0, 1}));
  EXPECT_NEAR(r.grid_length_m, 0.10, 1e-12);
  // Both orthogonal neighbours blocked: the only way out of the corner is diagonal, which is refused.
  const OccupancyGrid enclosed = grid_from_rows({
      "...",
      "#..",
      ".#.",
  });
  a.set_map(enclosed);
  const PlanResult none = a.plan(cx(g, 0), cy(g, 0), cx(g, 2), cy(g, 2));
  EXPECT_EQ(none.status, PlanStatus::kNoPath) << none.message;
  EXPECT_TRUE(none.cells.empty());
}

TEST(AStar, KeepsTheRobotRadiusFromObstacles) {
  // A wall with a 3-cell gap: its middle cell is exactly 2 cells (0.1 m) from the wall, so a 0.1 m
  // robot cannot pass; a 5-cell gap lets it through.
  for (int gap : {3, 5}) {
    OccupancyGrid g = free_grid(31, 31);
    const int lo = 15 - gap / 2;
    for (int x = 0; x < 31; ++x)
      if (x < lo || x >= lo + gap) g(x, 15) = kOccCell;
    AStarPlanner a(plain(0.1));
    a.set_map(g);
    const PlanResult r = a.plan(cx(g, 15), cy(g, 5), cx(g, 15), cy(g, 25));
    if (gap == 3) {
      EXPECT_EQ(r.status, PlanStatus::kNoPath);
    } else {
      ASSERT_TRUE(r.found()) << r.message;
      for (const CellIndex& c : r.cells) EXPECT_GT(a.distances()(c.x, c.y), 0.1 + 1e-6);
    }
  }
}

TEST(AStar, ReportsWhyThereIsNoPath) {
  const OccupancyGrid g = grid_from_rows({
      "??????????",
      "..........",
      "..........",
      "....#.....",
      "..........",
      "..........",
  });
  AStarParams p = plain(0.06);  // cells next to an obstacle are too close
  AStarPlanner none(p);
  EXPECT_EQ(none.plan(0.1, 0.1, 0.2, 0.1).status, PlanStatus::kNoMap);
  AStarPlanner a(p);
  a.set_map(g);
  const double fx = cx(g, 8), fy = cy(g, 1);
  struct Case {
    double sx, sy, gx, gy;
    PlanStatus expect;
    const char* word;
  } cases[] = {
      {-0.01, fy, fx, fy, PlanStatus::kStartOutsideMap, "start"},
      {fx, fy, 0.5, 0.31, PlanStatus::kGoalOutsideMap, "goal"},
      {cx(g, 4), cy(g, 2), fx, fy, PlanStatus::kStartInObstacle, "occupied"},
      {fx, fy, cx(g, 4), cy(g, 2), PlanStatus::kGoalInObstacle, "occupied"},
      {cx(g, 2), cy(g, 5), fx, fy, PlanStatus::kStartInUnknown, "unknown"},
      {fx, fy, cx(g, 2), cy(g, 5), PlanStatus::kGoalInUnknown, "unknown"},
      {cx(g, 5), cy(g, 2), fx, fy, PlanStatus::kStartTooCloseToObstacle, "radius"},
      {fx, fy, cx(g, 4), cy(g, 1), PlanStatus::kGoalTooCloseToObstacle, "radius"},
  };
  for (const Case& c : cases) {
    const PlanResult r = a.plan(c.sx, c.sy, c.gx, c.gy);
    EXPECT_EQ(r.status, c.expect) << to_string(c.expect) << " got " << to_string(r.status) << ": " << r.message;
    EXPECT_NE(r.message.find(c.word), std::string::npos) << r.message;
    EXPECT_FALSE(r.found());
    EXPECT_TRUE(r.cells.empty());
  }
  EXPECT_STREQ(to_string(PlanStatus::kGoalTooCloseToObstacle), "goal_too_close_to_obstacle");
  // With unknown cells free, the unknown row is a goal like any other.
  p.unknown_is_blocked = false;
  a.set_params(p);
  EXPECT_TRUE(a.plan(fx, fy, cx(g, 2), cy(g, 5)).found());
}

TEST(AStar, StartRecoveryPlansFromTheNearestSafeCell) {
  OccupancyGrid g = free_grid(30, 30);
  for (int y = 0; y < 30; ++y) g(10, y) = kOccCell;  // a wall at x = 10
  AStarParams p = plain(0.1);
  const double sx = cx(g, 11), sy = cy(g, 15);  // 1 cell from the wall: inside the margin
  AStarPlanner strict(p);
  strict.set_map(g);
  EXPECT_EQ(strict.plan(sx, sy, cx(g, 20), cy(g, 15)).status, PlanStatus::kStartTooCloseToObstacle);
  p.recover_start = true;
  AStarPlanner a(p);
  a.set_map(g);
  const PlanResult r = a.plan(sx, sy, cx(g, 20), cy(g, 15));
  ASSERT_TRUE(r.found()) << r.message;
  EXPECT_TRUE(r.start_recovered);
  EXPECT_EQ(r.start_cell, (CellIndex{13, 15}));  // the nearest cell more than 2 cells from the wall
  EXPECT_NE(r.message.find("nearest safe"), std::string::npos) << r.message;
  // Inside the wall itself, within the recovery radius: also recovered.
  const PlanResult in_wall = a.plan(cx(g, 10), sy, cx(g, 20), cy(g, 15));
  EXPECT_TRUE(in_wall.found());
  EXPECT_TRUE(in_wall.start_recovered);
  // Too far from any safe cell: no path, with the reason.
  p.start_recovery_radius_m = 0.05;
  a.set_params(p);
  const PlanResult far = a.plan(sx, sy, cx(g, 20), cy(g, 15));
  EXPECT_EQ(far.status, PlanStatus::kStartTooCloseToObstacle);
  EXPECT_NE(far.message.find("recovery"), std::string::npos) << far.message;
  // A safe start is never "recovered".
  EXPECT_FALSE(a.plan(cx(g, 20), cy(g, 5), cx(g, 20), cy(g, 15)).start_recovered);
}

TEST(AStar, ObstacleCostKeepsPathsAwayFromWalls) {
  // A wide room with a wall along the bottom: from one end to the other the shortest path hugs the
  // wall's margin; with the obstacle cost, the path runs farther from it.
  OccupancyGrid g = free_grid(60, 30);
  for (int x = 0; x < 60; ++x) g(x, 0) = kOccCell;
  const double sx = cx(g, 2), sy = cy(g, 3), gx = cx(g, 57), gy = cy(g, 3);
  AStarParams p = plain(0.1);
  AStarPlanner a(p);
  a.set_map(g);
  const PlanResult shortest = a.plan(sx, sy, gx, gy);
  p.obstacle_cost_weight = 2.0;
  p.obstacle_cost_distance_m = 0.4;
  a.set_params(p);
  const PlanResult away = a.plan(sx, sy, gx, gy);
  ASSERT_TRUE(shortest.found() && away.found());
  auto mean_clearance = [&](const PlanResult& r) {
    double s = 0.0;
    for (const CellIndex& c : r.cells) s += a.distances()(c.x, c.y);
    return s / r.cells.size();
  };
  EXPECT_GT(mean_clearance(away), mean_clearance(shortest) + 0.05);
  EXPECT_GE(away.grid_length_m, shortest.grid_length_m);
  EXPECT_GE(away.cost, away.grid_length_m);  // the penalty only adds
  EXPECT_NEAR(shortest.cost, shortest.grid_length_m, 1e-9);
}

TEST(AStar, ReusedBuffersGiveTheSameAnswers) {
  const OccupancyGrid g = random_grid(80, 60, 0.08, 10, 8, 42);
  AStarParams p;
  AStarPlanner reused(p);
  reused.set_map(g);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> ux(0, 79), uy(0, 59);
  for (int q = 0; q < 40; ++q) {
    const double sx = cx(g, ux(rng)), sy = cy(g, uy(rng)), gx = cx(g, ux(rng)), gy = cy(g, uy(rng));
    AStarPlanner fresh(p);
    fresh.set_map(g);
    const PlanResult a = reused.plan(sx, sy, gx, gy), b = fresh.plan(sx, sy, gx, gy);
    ASSERT_EQ(a.status, b.status);
    ASSERT_EQ(a.cells, b.cells);
    ASSERT_EQ(a.cost, b.cost);
  }
}

TEST(AStar, StartEqualsGoal) {
  const OccupancyGrid g = free_grid(10, 10);
  AStarPlanner a(plain());
  a.set_map(g);
  const PlanResult r = a.plan(0.22, 0.22, 0.23, 0.21);
  ASSERT_TRUE(r.found());
  EXPECT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.grid_length_m, 0.0);
}

TEST(AStar, NewMapReplacesTheOld) {
  OccupancyGrid g = free_grid(20, 20);
  AStarPlanner a(plain(0.0));
  a.set_map(g);
  EXPECT_TRUE(a.plan(cx(g, 1), cy(g, 10), cx(g, 18), cy(g, 10)).found());
  for (int y = 0; y < 20; ++y) g(10, y) = kOccCell;
  EXPECT_TRUE(a.set_map(g));
  EXPECT_EQ(a.plan(cx(g, 1), cy(g, 10), cx(g, 18), cy(g, 10)).status, PlanStatus::kNoPath);
  EXPECT_FALSE(a.set_map(g));  // unchanged obstacles: nothing recomputed
  g(10, 3) = kFreeCell;
  a.set_map(g);
  const PlanResult r = a.plan(cx(g, 1), cy(g, 10), cx(g, 18), cy(g, 10));
  ASSERT_TRUE(r.found());
  bool through_door = false;
  for (const CellIndex& c : r.cells) through_door = through_door || c == CellIndex{10, 3};
  EXPECT_TRUE(through_door);
}

}  // namespace
}  // namespace botlab

namespace botlab {
namespace {

TEST(AStar, NonFiniteAndHugeCoordinatesAreOutsideTheMap) {
  const OccupancyGrid g = test::free_grid(10, 10);
  AStarPlanner a;
  a.set_map(g);
  EXPECT_EQ(a.plan(std::nan(""), 0.2, 0.3, 0.3).status, PlanStatus::kStartOutsideMap);
  EXPECT_EQ(a.plan(0.25, 0.25, 1e300, 0.3).status, PlanStatus::kGoalOutsideMap);
  EXPECT_EQ(a.plan(0.25, 0.25, 0.25, -1e300).status, PlanStatus::kGoalOutsideMap);
  EXPECT_EQ(a.plan(0.25, std::numeric_limits<double>::infinity(), 0.3, 0.3).status, PlanStatus::kStartOutsideMap);
}

}  // namespace
}  // namespace botlab
