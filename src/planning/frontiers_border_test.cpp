// Free space that reaches the map's edge is a frontier: the map grows there (or the world goes on past a
// fixed map's edge), so exploration must not call such a map complete.
#include <gtest/gtest.h>

#include "planning/exploration.hpp"
#include "planning/exploration_test_util.hpp"
#include "planning/frontiers.hpp"

namespace botlab {
namespace {

// A 2 m x 1 m corridor (5 cm cells), walls along the bottom and top rows, open at both ends where it
// meets the grid's left and right edges; no unknown cell inside the grid.
OccupancyGrid open_corridor() {
  const std::string wall(40, '#'), free(40, '.');
  std::vector<std::string> rows{wall};
  for (int i = 0; i < 18; ++i) rows.push_back(free);
  rows.push_back(wall);
  return test::grid_from_rows(rows, 0.05, -1.0, -0.5);
}

TEST(FrontiersAtTheEdge, FreeCellsOnTheGridBorderAreFrontierCells) {
  const OccupancyGrid map = open_corridor();
  const std::vector<std::size_t> cells = find_frontier_cells(map);
  // The free cells of the left and right columns: 18 each.
  ASSERT_EQ(cells.size(), 36u);
  for (std::size_t i : cells) {
    const CellIndex c = map.geometry().cell_of_index(i);
    EXPECT_TRUE(c.x == 0 || c.x == 39) << c.x << "," << c.y;
  }
  const FrontierSet fs = find_frontiers(map, Pose2D{0.0, 0.0, 0.0});
  ASSERT_EQ(fs.frontiers.size(), 2u);  // kept: the outside is no small hole
  EXPECT_EQ(fs.dropped_holes, 0);
  for (const Frontier& f : fs.frontiers) EXPECT_TRUE(f.has_goal);
}

TEST(FrontiersAtTheEdge, ExplorationIsNotCompleteWhileFreeSpaceReachesTheMapEdge) {
  const OccupancyGrid map = open_corridor();
  Exploration ex(ExplorationParams{},
                 [](const Pose2D& s, const Pose2D& g, const OccupancyGrid& m) { return test::grid_planner(s, g, m); });
  const Pose2D home{0.0, 0.0, 0.0};  // the robot stands at home: a map without frontiers completes at once
  bool explored = false;
  for (int k = 0; k < 50; ++k) {
    const ExplorationStep s = ex.update(1'000'000 + k * 100'000, &home, &map);
    ASSERT_NE(s.status.state, ExplorationState::kCompleted) << "update " << k;
    ASSERT_NE(s.status.status, ExplorationStatusCode::kComplete) << "update " << k;
    explored = explored || s.status.state == ExplorationState::kExploringMap;
  }
  EXPECT_TRUE(explored);
  EXPECT_TRUE(ex.has_goal());
  // Its goal lies toward one of the open ends.
  EXPECT_GT(std::abs(ex.goal().x), 0.5);
}

}  // namespace
}  // namespace botlab
