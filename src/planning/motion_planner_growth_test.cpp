// motion_planner follows a map whose origin and size change between messages (a growing SLAM map):
// paths stay in world coordinates, goals beyond the old edge become plannable once the map holds them.
#include <gtest/gtest.h>

#include "planning/motion_planner.hpp"
#include "planning/path_safety.hpp"
#include "planning/planning_test_grids.hpp"

namespace botlab {
namespace {

using namespace test;

// A 4 m x 2 m room (corner at the world origin) with a wall at x = 2.0 m and one door at y = 0.3-0.75 m.
OccupancyGrid room() {
  OccupancyGrid g = free_grid(80, 40);
  for (int y = 0; y < 40; ++y)
    if (y < 6 || y > 14) g(40, y) = kOccCell;
  return g;
}

// The room grown (whole 1 m blocks) to hold [x0, x1] x [y0, y1], the new cells free.
OccupancyGrid grown(const OccupancyGrid& base, double x0, double y0, double x1, double y1) {
  OccupancyGrid g = base;
  EXPECT_TRUE(g.grow_to_include(x0, y0, x1, y1, 20, 1u << 24));
  const GridGeometry& b = base.geometry();
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const CellIndex c = b.world_to_cell(g.geometry().cell_center_x(x), g.geometry().cell_center_y(y));
      if (!b.contains(c)) g(x, y) = kFreeCell;
    }
  return g;
}

// Every pose of the path lies in a free cell of `map`, looked up by its world position.
void expect_in_free_cells(const std::vector<Pose2D>& path, const OccupancyGrid& map) {
  for (const Pose2D& p : path) {
    const CellIndex c = map.geometry().world_to_cell(p.x, p.y);
    ASSERT_TRUE(map.contains(c.x, c.y)) << p.x << "," << p.y;
    EXPECT_TRUE(map.is_free(c.x, c.y)) << p.x << "," << p.y;
  }
}

TEST(MotionPlannerGrowingMap, PlansInWorldCoordinatesAcrossMapsWithOtherOriginsAndSizes) {
  MotionPlanner mp;
  const OccupancyGrid first = room();
  mp.on_map(first);
  mp.on_pose({0.5, 1.5, 0.0});
  // A goal beyond the first map's edge (x > 4 m, y < 0) cannot be planned yet.
  const std::optional<PlannedPath> before = mp.set_goal({5.5, -0.5, 0.0});
  ASSERT_TRUE(before);
  EXPECT_FALSE(before->result.found());

  // The map grows left, right and down: another origin and size. The planner retries and finds the goal.
  const OccupancyGrid second = grown(first, -1.2, -1.4, 6.0, 1.0);
  ASSERT_NE(second.geometry().origin_x, first.geometry().origin_x);
  ASSERT_NE(second.geometry().origin_y, first.geometry().origin_y);
  ASSERT_GT(second.width(), first.width());
  const std::optional<PlannedPath> after = mp.on_map(second);
  ASSERT_TRUE(after);
  ASSERT_TRUE(after->result.found()) << after->result.message;
  EXPECT_EQ(after->reason, PlanReason::kRetry);
  const std::vector<Pose2D>& path = after->poses;
  ASSERT_GE(path.size(), 2u);
  EXPECT_NEAR(path.front().x, 0.5, 1e-9);
  EXPECT_NEAR(path.front().y, 1.5, 1e-9);
  EXPECT_NEAR(path.back().x, 5.5, 1e-9);
  EXPECT_NEAR(path.back().y, -0.5, 1e-9);
  EXPECT_EQ(mp.astar().geometry().width, second.width());
  EXPECT_TRUE(check_path_safety(path, mp.astar().distances(), 0.1).safe);
  expect_in_free_cells(path, second);
  // Through the door, in world coordinates: the path crosses x = 2 m below y = 0.75 m (or around the
  // wall's lower end, which the grown map opened at y < 0).
  bool crossed_low = false;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    if ((path[i].x - 2.025) * (path[i + 1].x - 2.025) <= 0.0)
      crossed_low = crossed_low || std::min(path[i].y, path[i + 1].y) < 0.75;
  EXPECT_TRUE(crossed_low);

  // Another growth (up and left) that changes nothing under the path: no replan, the path is still clear.
  const OccupancyGrid third = grown(second, -3.5, -1.4, 6.0, 3.5);
  ASSERT_NE(third.geometry().origin_x, second.geometry().origin_x);
  EXPECT_FALSE(mp.on_map(third));
  EXPECT_TRUE(mp.rest_of_path_clear());
  // A wall across the path, drawn in the third map's cells, is found at its world position: replan.
  OccupancyGrid blocked = third;
  const CellIndex c = blocked.geometry().world_to_cell(4.5, 0.0);
  for (int y = c.y - 40; y <= c.y + 40; ++y)
    if (blocked.contains(c.x, y)) blocked(c.x, y) = kOccCell;
  const std::optional<PlannedPath> re = mp.on_map(blocked);
  ASSERT_TRUE(re);
  EXPECT_EQ(re->reason, PlanReason::kMapChanged);
}

}  // namespace
}  // namespace botlab
