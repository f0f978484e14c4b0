#include "planning/path_pruning.hpp"

#include <cmath>
#include <random>
#include <utility>

#include <gtest/gtest.h>

#include "planning/path_msg.hpp"
#include "planning/path_safety.hpp"
#include "planning/planning_test_grids.hpp"

namespace botlab {
namespace {

using namespace test;

TEST(PathPruning, StraightAndLShapedCorridors) {
  // An L-shaped corridor 5 cells wide: the pruned path is start, one corner, goal.
  OccupancyGrid g = free_grid(40, 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x)
      if (!((x >= 2 && x <= 6 && y >= 2) || (y >= 33 && y <= 37 && x >= 2))) g(x, y) = kOccCell;
  AStarParams p;
  p.robot_radius_m = 0.1;
  AStarPlanner a(p);
  a.set_map(g);
  const Pose2D s{cx(g, 4), cy(g, 4), 0.0}, t{cx(g, 36), cy(g, 35), 0.3};
  const PlanResult r = a.plan(s.x, s.y, t.x, t.y);
  ASSERT_TRUE(r.found()) << r.message;
  const std::vector<Pose2D> path = make_path(r, a.distances(), s, t, t.theta, PruneParams{0.1});
  // Start, goal and the corner: one waypoint, or two when the path cuts across the corner's free square.
  ASSERT_GE(path.size(), 3u);
  ASSERT_LE(path.size(), 4u);
  EXPECT_EQ(path.front().x, s.x);
  EXPECT_EQ(path.back().x, t.x);
  EXPECT_TRUE(check_path_safety(path, a.distances(), 0.1).safe);
  // Headings: towards the next pose; the last keeps the goal's.
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    EXPECT_NEAR(path[i].theta, std::atan2(path[i + 1].y - path[i].y, path[i + 1].x - path[i].x), 1e-12);
  EXPECT_NEAR(path.back().theta, 0.3, 1e-12);
  // Without a goal heading: the last segment's.
  const std::vector<Pose2D> p2 = make_path(r, a.distances(), s, t, std::nullopt, PruneParams{0.1});
  EXPECT_NEAR(p2.back().theta, p2[p2.size() - 2].theta, 1e-12);
  // Open straight line: start and goal only.
  const PlanResult line = a.plan(cx(g, 4), cy(g, 5), cx(g, 4), cy(g, 30));
  EXPECT_EQ(make_path(line, a.distances(), {cx(g, 4), cy(g, 5), 0}, {cx(g, 4), cy(g, 30), 0}, std::nullopt,
                      PruneParams{0.1})
                .size(),
            2u);
}

TEST(PathPruning, EveryKeptWaypointIsNeededAndSegmentsStayClear) {
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    const OccupancyGrid g = random_grid(60, 60, 0.03, 12, 10, seed);
    AStarParams p;
    AStarPlanner a(p);
    a.set_map(g);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> u(0, 59);
    for (int q = 0; q < 20; ++q) {
      const Pose2D s{cx(g, u(rng)), cy(g, u(rng)), 0.0}, t{cx(g, u(rng)), cy(g, u(rng)), 0.0};
      const PlanResult r = a.plan(s.x, s.y, t.x, t.y);
      if (!r.found()) continue;
      const std::vector<Pose2D> path = make_path(r, a.distances(), s, t, std::nullopt, PruneParams{0.1});
      ASSERT_GE(path.size(), 2u);
      for (std::size_t i = 1; i < path.size(); ++i)
        ASSERT_TRUE(segment_is_clear(a.distances(), path[i - 1].x, path[i - 1].y, path[i].x, path[i].y, 0.1));
      for (std::size_t k = 1; k + 1 < path.size(); ++k)
        ASSERT_FALSE(segment_is_clear(a.distances(), path[k - 1].x, path[k - 1].y, path[k + 1].x, path[k + 1].y, 0.1))
            << "waypoint " << k << " could go, seed " << seed;
      ASSERT_TRUE(check_path_safety(path, a.distances(), 0.1).safe);
    }
  }
}

TEST(PathPruning, RecoveredStartKeepsItsFirstLeg) {
  OccupancyGrid g = free_grid(40, 20);
  for (int y = 0; y < 20; ++y) g(10, y) = kOccCell;
  AStarParams p;
  p.recover_start = true;
  AStarPlanner a(p);
  a.set_map(g);
  const Pose2D s{cx(g, 11), cy(g, 10), 0.0}, t{cx(g, 35), cy(g, 10), 0.0};
  const PlanResult r = a.plan(s.x, s.y, t.x, t.y);
  ASSERT_TRUE(r.found() && r.start_recovered);
  const std::vector<Pose2D> path = make_path(r, a.distances(), s, t, std::nullopt, PruneParams{0.1});
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path[0].x, s.x);
  EXPECT_NEAR(path[1].x, cx(g, r.start_cell.x), 1e-12);  // the safe cell is kept
  EXPECT_NEAR(path[1].y, cy(g, r.start_cell.y), 1e-12);
  EXPECT_TRUE(check_path_safety({path.begin() + 1, path.end()}, a.distances(), 0.1).safe);
}

TEST(PathPruning, NoPathIsTheStartAloneAndConvertsToALengthOneMessage) {
  const OccupancyGrid g = free_grid(10, 10);
  AStarPlanner a;
  a.set_map(g);
  const PlanResult r = a.plan(0.25, 0.25, 5.0, 5.0);
  ASSERT_FALSE(r.found());
  const Pose2D s{0.25, 0.25, 1.0};
  const std::vector<Pose2D> path = make_path(r, a.distances(), s, {5.0, 5.0, 0.0}, std::nullopt, PruneParams{});
  ASSERT_EQ(path.size(), 1u);
  const robot_path_t msg = path_to_msg(path, 123);
  EXPECT_EQ(msg.path_length, 1);
  EXPECT_EQ(msg.utime, 123);
  EXPECT_FLOAT_EQ(msg.path[0].theta, 1.0f);
  const std::vector<Pose2D> back = path_from_msg(msg);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_NEAR(back[0].x, 0.25, 1e-6);
}

TEST(PathPruning, HeadingsOfAHandMadePath) {
  std::vector<Pose2D> p{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  assign_headings(&p, std::nullopt);
  EXPECT_NEAR(p[0].theta, 0.0, 1e-12);
  EXPECT_NEAR(p[1].theta, kPi / 2, 1e-12);
  EXPECT_NEAR(p[2].theta, kPi, 1e-12);
  EXPECT_NEAR(p[3].theta, kPi, 1e-12);
  assign_headings(&p, -0.5);
  EXPECT_NEAR(p[3].theta, -0.5, 1e-12);
  EXPECT_NEAR(path_length(p), 3.0, 1e-12);
}

}  // namespace
}  // namespace botlab
