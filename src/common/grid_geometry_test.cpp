#include <gtest/gtest.h>

#include "common/grid_geometry.hpp"

using namespace botlab;

TEST(GridGeometry, CellsCoverHalfOpenIntervals) {
  const GridGeometry g{-5.0, -5.0, 0.05, 200, 200};
  EXPECT_EQ(g.world_to_cell(-5.0, -5.0), (CellIndex{0, 0}));
  EXPECT_EQ(g.world_to_cell(0.0, 0.0), (CellIndex{100, 100}));
  EXPECT_EQ(g.world_to_cell(-0.0001, 0.0499), (CellIndex{99, 100}));
  EXPECT_EQ(g.world_to_cell(-5.01, 4.99), (CellIndex{-1, 199}));
  EXPECT_FALSE(g.contains(g.world_to_cell(-5.01, 0)));
  EXPECT_FALSE(g.contains(g.world_to_cell(5.0, 0)));
  EXPECT_NEAR(g.cell_center_x(100), 0.025, 1e-12);
}

TEST(GridGeometry, IndexRoundTrip) {
  const GridGeometry g{0, 0, 0.1, 7, 3};
  for (std::size_t i = 0; i < g.num_cells(); ++i) EXPECT_EQ(g.index(g.cell_of_index(i)), i);
  EXPECT_EQ(g.index(2, 1), 9u);
}
