#include "planning/motion_planner.hpp"

#include <gtest/gtest.h>

#include "planning/path_safety.hpp"
#include "planning/planning_test_grids.hpp"

namespace botlab {
namespace {

using namespace test;

// A 4 m x 2 m room with two doors in a middle wall, at y = 0.5 and y = 1.5.
OccupancyGrid room(bool lower_door_open = true) {
  OccupancyGrid g = free_grid(80, 40);
  for (int y = 0; y < 40; ++y) {
    const bool lower = y >= 6 && y <= 14, upper = y >= 26 && y <= 34;
    if (!(upper || (lower && lower_door_open))) g(40, y) = kOccCell;
  }
  return g;
}

TEST(MotionPlanner, PlansWhenMapPoseAndGoalAreKnownInAnyOrder) {
  MotionPlanner mp;
  EXPECT_FALSE(mp.set_goal({3.5, 0.5, 0.0}));  // no map, no pose yet
  EXPECT_FALSE(mp.on_pose({0.5, 0.5, 0.0}));   // still no map
  const std::optional<PlannedPath> p = mp.on_map(room());
  ASSERT_TRUE(p);
  ASSERT_TRUE(p->result.found()) << p->result.message;
  EXPECT_EQ(p->reason, PlanReason::kNewGoal);
  EXPECT_GE(p->poses.size(), 2u);
  EXPECT_NEAR(p->poses.front().x, 0.5, 1e-12);
  EXPECT_NEAR(p->poses.back().x, 3.5, 1e-12);
  EXPECT_TRUE(check_path_safety(p->poses, mp.astar().distances(), 0.1).safe);
  EXPECT_EQ(mp.current_path().size(), p->poses.size());
  // The same map again: nothing to do.
  EXPECT_FALSE(mp.on_map(room()));
  // A new goal plans at once.
  const std::optional<PlannedPath> q = mp.set_goal({3.5, 1.5, 1.0});
  ASSERT_TRUE(q && q->result.found());
  EXPECT_NEAR(q->poses.back().theta, 1.0, 1e-12);
}

TEST(MotionPlanner, ReplansWhenTheMapBlocksThePath) {
  MotionPlanner mp;
  mp.on_map(room());
  mp.on_pose({0.5, 0.5, 0.0});
  const std::optional<PlannedPath> first = mp.set_goal({3.5, 0.5, 0.0});
  ASSERT_TRUE(first && first->result.found());
  // The path goes through the lower door; a change far from it does not replan.
  OccupancyGrid g = room();
  g(5, 38) = kOccCell;
  EXPECT_FALSE(mp.on_map(g));
  EXPECT_TRUE(mp.rest_of_path_clear());
  // Closing the lower door does.
  OccupancyGrid closed = room(false);
  closed(5, 38) = kOccCell;
  const std::optional<PlannedPath> re = mp.on_map(closed);
  ASSERT_TRUE(re);
  EXPECT_EQ(re->reason, PlanReason::kMapChanged);
  ASSERT_TRUE(re->result.found()) << re->result.message;
  EXPECT_TRUE(check_path_safety(re->poses, mp.astar().distances(), 0.1).safe);
  bool high = false;  // through the upper door now
  for (const Pose2D& p : re->poses) high = high || p.y > 1.2;
  EXPECT_TRUE(high);
}

TEST(MotionPlanner, NoPathIsALengthOnePathAndIsRetriedWhenTheMapChanges) {
  OccupancyGrid g = room(false);
  for (int y = 26; y <= 34; ++y) g(40, y) = kOccCell;  // both doors shut
  MotionPlanner mp;
  mp.on_map(g);
  mp.on_pose({0.5, 0.5, 0.2});
  const std::optional<PlannedPath> none = mp.set_goal({3.5, 0.5, 0.0});
  ASSERT_TRUE(none);
  EXPECT_EQ(none->result.status, PlanStatus::kNoPath);
  ASSERT_EQ(none->poses.size(), 1u);
  EXPECT_NEAR(none->poses[0].x, 0.5, 1e-12);
  const std::optional<PlannedPath> retry = mp.on_map(room());  // the doors open
  ASSERT_TRUE(retry);
  EXPECT_EQ(retry->reason, PlanReason::kRetry);
  EXPECT_TRUE(retry->result.found());
}

TEST(MotionPlanner, RecoversAStartInAMarginAndStopsAtTheGoal) {
  MotionPlanner mp;  // start recovery is on by default in the motion planner
  mp.on_map(room());
  mp.on_pose({2.0 + 0.06, 1.0, 0.0});  // 1 cell beside the wall (x = 2.0 .. 2.05)
  const std::optional<PlannedPath> p = mp.set_goal({3.5, 1.0, 0.0});
  ASSERT_TRUE(p && p->result.found()) << (p ? p->result.message : "");
  EXPECT_TRUE(p->result.start_recovered);
  // Arrived: later map changes do not replan.
  mp.on_pose({3.5, 1.0, 0.0});
  EXPECT_FALSE(mp.goal());
  EXPECT_FALSE(mp.on_map(room(false)));
}

TEST(MotionPlanner, PlanBetweenLeavesTheStateAlone) {
  MotionPlanner mp;
  mp.on_map(room());
  const PlannedPath p = mp.plan_between({0.5, 0.5, 0}, {3.5, 1.5, 0});
  EXPECT_TRUE(p.result.found());
  EXPECT_FALSE(mp.goal());
  EXPECT_TRUE(mp.current_path().empty());
  // plan_on takes the map with the query.
  OccupancyGrid closed = room(false);
  for (int y = 26; y <= 34; ++y) closed(40, y) = kOccCell;
  EXPECT_EQ(mp.plan_on(closed, {0.5, 0.5, 0}, {3.5, 1.5, 0}).result.status, PlanStatus::kNoPath);
  EXPECT_TRUE(mp.plan_on(room(), {0.5, 0.5, 0}, {3.5, 1.5, 0}).result.found());
}

}  // namespace
}  // namespace botlab
