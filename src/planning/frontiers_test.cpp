#include "planning/frontiers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "planning/exploration_test_util.hpp"

namespace botlab {
namespace {

using test::grid_from_rows;

// The definitions on small grids drawn without walls at their edges: the edge closes the world.
FrontierParams loose() {
  FrontierParams p;
  p.min_frontier_cells = 1;
  p.min_unknown_region_cells = 0;
  p.outside_is_unknown = false;
  return p;
}

std::vector<CellIndex> cells_of(const GridGeometry& g, const std::vector<std::size_t>& idx) {
  std::vector<CellIndex> out;
  for (std::size_t i : idx) out.push_back(g.cell_of_index(i));
  return out;
}

TEST(Frontiers, ExactFrontierCellsFourNeighbours) {
  const OccupancyGrid map = grid_from_rows({
      "....??",
      "....??",
      "...#??",
  });
  const auto cells = cells_of(map.geometry(), find_frontier_cells(map, loose()));
  // Free cells with an unknown 4-neighbour: x = 3 on rows 0 and 1 (row 2 has a wall there).
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[0], (CellIndex{3, 0}));
  EXPECT_EQ(cells[1], (CellIndex{3, 1}));
}

TEST(Frontiers, EightNeighbourDefinitionAddsDiagonalContacts) {
  const OccupancyGrid map = grid_from_rows({
      "....",
      "....",
      "...?",
  });
  FrontierParams p = loose();
  EXPECT_EQ(find_frontier_cells(map, p).size(), 2u);  // (3,1) above it and (2,2) beside it
  p.four_neighbour_frontier = false;
  EXPECT_EQ(find_frontier_cells(map, p).size(), 3u);  // + (2,1) diagonal
}

TEST(Frontiers, OutsideTheGridIsUnknownUnlessTheEdgeClosesTheWorld) {
  const OccupancyGrid map = grid_from_rows({"....", "....", "...."});
  EXPECT_TRUE(find_frontier_cells(map, loose()).empty());
  FrontierParams p = loose();
  p.outside_is_unknown = true;
  EXPECT_EQ(find_frontier_cells(map, p).size(), 10u);  // every cell on the border
}

TEST(Frontiers, GroupsAreEightConnectedComponents) {
  // Three runs: column x=2 rows 0-1, a diagonal staircase touching it, and a separate one on the right.
  const OccupancyGrid map = grid_from_rows({
      "..?#.?",
      "..?#.?",
      "...?#.",
      "....?#",
  });
  const auto frontier = find_frontier_cells(map, loose());
  const auto groups = group_frontier_cells(map.geometry(), frontier);
  // Cells: (1,0),(1,1) left of the '?' column; (2,2) below (2,1)? and beside (3,2); (3,3) beside (4,3);
  // (4,0),(4,1) left of the right '?' column; (5,2) below (5,1).
  std::set<std::pair<int, int>> all;
  for (const auto& gr : groups)
    for (std::size_t i : gr) all.insert({map.geometry().cell_of_index(i).x, map.geometry().cell_of_index(i).y});
  const std::set<std::pair<int, int>> expected{{1, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 0}, {4, 1}, {5, 2}};
  EXPECT_EQ(all, expected);
  // Left: (1,0)-(1,1)-(2,2)-(3,3) chain diagonally; right: (4,0)-(4,1)-(5,2).
  ASSERT_EQ(groups.size(), 2u);
  std::vector<std::size_t> sizes{groups[0].size(), groups[1].size()};
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{3, 4}));
}

TEST(Frontiers, SmallGroupsAndHolesAreDropped) {
  // A 10-cell frontier against unknown space on the right, a 4-cell one (too small) bottom-left, and a
  // 2 x 2 unmapped hole inside the free space (a hole, not unexplored space).
  std::vector<std::string> rows(12, std::string(20, '.'));
  for (auto& r : rows) r.replace(14, 6, "??????");
  rows[0].replace(0, 3, "???");
  rows[6][5] = rows[6][6] = rows[7][5] = rows[7][6] = '?';  // a 2 x 2 hole: 8 frontier cells around it
  for (int y = 0; y < 12; ++y) rows[y][13] = y < 2 ? '#' : '.';  // x = 13: walls on rows 0-1
  const OccupancyGrid map = grid_from_rows(rows);
  FrontierParams p;
  p.min_frontier_cells = 5;
  p.min_unknown_region_cells = 12;
  p.outside_is_unknown = false;
  const FrontierSet fs = find_frontiers(map, Pose2D{0.3, 0.3, 0}, p);
  ASSERT_EQ(fs.frontiers.size(), 1u);
  EXPECT_EQ(fs.frontiers[0].cells.size(), 10u);  // x = 13, rows 2..11
  for (const CellIndex& c : fs.frontiers[0].cells) EXPECT_EQ(c.x, 13);
  EXPECT_EQ(fs.dropped_holes, 1);   // the hole's 8 cells border only 4 unknown cells
  EXPECT_EQ(fs.dropped_small, 1);   // the 3-unknown corner: (0..2,1) and (3,0) = 4 cells < 5
  EXPECT_NEAR(fs.frontiers[0].length_m, 0.5, 1e-9);
  EXPECT_GE(fs.frontiers[0].unknown_cells, 12 * 6);
}

// A room 2 m x 1.5 m with walls, open on the right onto unknown space; the robot on the left.
OccupancyGrid room_open_right() {
  std::vector<std::string> rows;
  const int w = 50, h = 30;
  for (int y = 0; y < h; ++y) {
    std::string r(w, '?');
    for (int x = 0; x < 40; ++x) r[x] = (y == 0 || y == h - 1 || x == 0) ? '#' : '.';
    rows.push_back(r);
  }
  return grid_from_rows(rows);
}

TEST(Frontiers, GoalIsSafeReachableAndNearTheFrontier) {
  const OccupancyGrid map = room_open_right();
  FrontierParams p;
  const Pose2D robot{0.5, 0.75, 0};
  const FrontierSet fs = find_frontiers(map, robot, p);
  ASSERT_EQ(fs.frontiers.size(), 1u);
  const Frontier& f = fs.frontiers[0];
  EXPECT_EQ(f.cells.size(), 28u);  // x = 39, rows 1..28
  ASSERT_TRUE(f.has_goal);
  DistanceFieldParams dp;
  dp.unknown_is_obstacle = true;
  const DistanceField dist(map, dp);
  // Safe: clear of walls AND of the unknown by radius + margin; free; reachable; near the frontier.
  EXPECT_LT(map(f.goal_cell.x, f.goal_cell.y), 0);
  EXPECT_GE(dist(f.goal_cell.x, f.goal_cell.y), p.safe_distance_m() - 1e-6);
  EXPECT_TRUE(fs.reach.reachable(f.goal_cell));
  EXPECT_LT(std::hypot(f.goal_x - f.middle_x, f.goal_y - f.middle_y), 0.3);
  EXPECT_NEAR(f.middle_y, 0.725, 0.051);
  EXPECT_NEAR(f.centroid_x, 39.5 * 0.05, 1e-9);
  // Path cost ~ the straight line from the robot to the goal (it is all open).
  EXPECT_NEAR(f.path_cost_m, std::hypot(f.goal_x - robot.x, f.goal_y - robot.y), 0.06);
  EXPECT_FALSE(fs.reach.start_adjusted);
}

TEST(Frontiers, PathCostFollowsCorridorsNotStraightLines) {
  // An L corridor: the robot at the bottom-left, the frontier at the top-right end, a wall between.
  std::vector<std::string> rows(40, std::string(40, '#'));
  for (int y = 1; y < 9; ++y)
    for (int x = 1; x < 39; ++x) rows[y][x] = '.';  // bottom corridor
  for (int y = 1; y < 39; ++y)
    for (int x = 31; x < 39; ++x) rows[y][x] = '.';  // right corridor going up
  for (int x = 31; x < 39; ++x) rows[39][x] = '?';   // unknown at the top end, and beyond
  for (int k = 0; k < 10; ++k) rows.push_back(std::string(40, '?'));
  const OccupancyGrid map = grid_from_rows(rows);
  const Pose2D robot{0.25, 0.25, 0};
  const FrontierSet fs = find_frontiers(map, robot, FrontierParams{});
  ASSERT_EQ(fs.frontiers.size(), 1u);
  ASSERT_TRUE(fs.frontiers[0].has_goal);
  const Frontier& f = fs.frontiers[0];
  const double straight = std::hypot(f.goal_x - robot.x, f.goal_y - robot.y);
  EXPECT_GT(f.path_cost_m, straight + 0.3);
  EXPECT_LT(f.path_cost_m, (f.goal_x - robot.x) + (f.goal_y - robot.y) + 0.05);  // at most the L
}

TEST(Frontiers, GapNarrowerThanTheRobotIsNotAGoalBehindIt) {
  // A room (left) with a 2-cell (10 cm) gap in its right wall; mapped free space behind the gap with a
  // frontier further right. The gap's near side is reachable; the far frontier has no reachable goal.
  std::vector<std::string> rows;
  const int w = 60, h = 30;
  for (int y = 0; y < h; ++y) {
    std::string r(w, '.');
    for (int x = 0; x < w; ++x) {
      if (y == 0 || y == h - 1 || x == 0) r[x] = '#';
      if (x == 25 && !(y == 14 || y == 15)) r[x] = '#';
      if (x >= 50) r[x] = '?';
    }
    rows.push_back(r);
  }
  const OccupancyGrid map = grid_from_rows(rows);
  const FrontierSet fs = find_frontiers(map, Pose2D{0.5, 0.75, 0}, FrontierParams{});
  ASSERT_EQ(fs.frontiers.size(), 1u);
  EXPECT_FALSE(fs.frontiers[0].has_goal);  // behind a gap the robot cannot pass
  EXPECT_EQ(fs.without_goal, 1);
  // No safe cell on the far side is reachable.
  for (int x = 26; x < 50; ++x)
    for (int y = 0; y < h; ++y) EXPECT_FALSE(fs.reach.reachable({x, y}));
}

TEST(Frontiers, FrontierInsideAGapNarrowerThanTheRobotHasNoGoal) {
  // The room's right wall (x = 25) has a 2-cell (10 cm) gap onto unknown space: its frontier is the gap.
  std::vector<std::string> rows;
  for (int y = 0; y < 30; ++y) {
    std::string r(40, '?');
    for (int x = 0; x <= 25; ++x) r[x] = (y == 0 || y == 29 || x == 0 || (x == 25 && y != 14 && y != 15)) ? '#' : '.';
    rows.push_back(r);
  }
  const OccupancyGrid map = grid_from_rows(rows);
  FrontierSet fs = find_frontiers(map, Pose2D{0.5, 0.75, 0}, FrontierParams{});
  EXPECT_TRUE(fs.frontiers.empty());  // 2 cells: too small to matter
  EXPECT_EQ(fs.dropped_small, 1);
  FrontierParams p;
  p.min_frontier_cells = 1;
  fs = find_frontiers(map, Pose2D{0.5, 0.75, 0}, p);
  ASSERT_EQ(fs.frontiers.size(), 1u);
  EXPECT_EQ(fs.frontiers[0].cells.size(), 2u);
  EXPECT_FALSE(fs.frontiers[0].has_goal);  // the robot does not fit into the gap: no goal to drive to
  // A door the robot fits through (8 cells = 0.4 m) gets a goal in front of it.
  for (int y = 11; y < 19; ++y) rows[y][25] = '.';
  fs = find_frontiers(grid_from_rows(rows), Pose2D{0.5, 0.75, 0}, FrontierParams{});
  ASSERT_EQ(fs.frontiers.size(), 1u);
  EXPECT_TRUE(fs.frontiers[0].has_goal);
}

TEST(Frontiers, StartInAnObstacleMarginIsMovedToTheNearestSafeCell) {
  const OccupancyGrid map = room_open_right();
  // 7 cm from the bottom wall's cell centres: inside the 0.15 m safety distance.
  const FrontierSet fs = find_frontiers(map, Pose2D{1.0, 0.05 + 0.025 + 0.07, 0}, FrontierParams{});
  ASSERT_TRUE(fs.reach.start_valid);
  EXPECT_TRUE(fs.reach.start_adjusted);
  EXPECT_NE(fs.reach.start_cell, fs.reach.robot_cell);
  EXPECT_EQ(fs.reach.start_cell.x, fs.reach.robot_cell.x);  // straight up, the nearest safe cell
  ASSERT_EQ(fs.frontiers.size(), 1u);
  EXPECT_TRUE(fs.frontiers[0].has_goal);
}

TEST(Frontiers, RobotOutsideTheMapReachesNothing) {
  const OccupancyGrid map = room_open_right();
  const FrontierSet fs = find_frontiers(map, Pose2D{-5, -5, 0}, FrontierParams{});
  EXPECT_FALSE(fs.reach.start_valid);
  ASSERT_EQ(fs.frontiers.size(), 1u);
  EXPECT_FALSE(fs.frontiers[0].has_goal);
}

TEST(Frontiers, SeededRandomGridsKeepTheDefinitions) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> kind(0, 9);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::string> rows(30, std::string(40, '.'));
    for (auto& r : rows)
      for (char& c : r) {
        const int k = kind(rng);
        c = k < 6 ? '.' : (k < 8 ? '?' : '#');
      }
    const OccupancyGrid map = grid_from_rows(rows);
    const GridGeometry& g = map.geometry();
    const FrontierParams p = loose();
    const auto cells = find_frontier_cells(map, p);
    std::vector<int> group_of(g.num_cells(), -1);
    const auto groups = group_frontier_cells(g, cells);
    std::size_t total = 0;
    for (std::size_t k = 0; k < groups.size(); ++k) {
      total += groups[k].size();
      for (std::size_t i : groups[k]) {
        EXPECT_EQ(group_of[i], -1);  // each cell in one group
        group_of[i] = static_cast<int>(k);
      }
    }
    EXPECT_EQ(total, cells.size());
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        bool unknown_nbr = false;
        const int d4[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (auto& d : d4) unknown_nbr |= map.contains(x + d[0], y + d[1]) && map.is_unknown(x + d[0], y + d[1]);
        const bool frontier = map.is_free(x, y) && unknown_nbr;
        EXPECT_EQ(frontier, group_of[g.index(x, y)] >= 0) << x << "," << y;
        // 8-adjacent frontier cells share a group.
        if (!frontier) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if (map.contains(x + dx, y + dy) && group_of[g.index(x + dx, y + dy)] >= 0) {
              EXPECT_EQ(group_of[g.index(x + dx, y + dy)], group_of[g.index(x, y)]);
            }
      }
    // Goals, when found, are safe free reachable cells.
    DistanceFieldParams dp;
    dp.unknown_is_obstacle = true;
    const DistanceField dist(map, dp);
    const FrontierSet fs = find_frontiers(map, dist, Pose2D{1.0, 0.75, 0}, FrontierParams{});
    for (const Frontier& f : fs.frontiers) {
      if (!f.has_goal) continue;
      EXPECT_TRUE(map.is_free(f.goal_cell.x, f.goal_cell.y));
      EXPECT_GE(dist(f.goal_cell.x, f.goal_cell.y), FrontierParams{}.safe_distance_m() - 1e-6);
      EXPECT_TRUE(fs.reach.reachable(f.goal_cell));
    }
  }
}

}  // namespace
}  // namespace botlab
