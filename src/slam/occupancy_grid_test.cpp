#include <gtest/gtest.h>

#include "slam/map_image.hpp"
#include "slam/occupancy_grid.hpp"
#include "slam/occupancy_grid_msg.hpp"

using namespace botlab;

TEST(OccupancyGrid, CenteredBotlabGrid) {
  const auto g = OccupancyGrid::centered(10, 10, 0.05);
  EXPECT_EQ(g.width(), 200);
  EXPECT_EQ(g.height(), 200);
  EXPECT_DOUBLE_EQ(g.geometry().origin_x, -5.0);
  EXPECT_EQ(g.geometry().world_to_cell(0, 0), (CellIndex{100, 100}));
}

TEST(OccupancyGrid, SaturatingAddNeverWraps) {
  EXPECT_EQ(saturating_add(120, 10), 127);
  EXPECT_EQ(saturating_add(-120, -10), -127);
  EXPECT_EQ(saturating_add(5, -3), 2);
}

TEST(OccupancyGrid, MessageRoundTrip) {
  OccupancyGrid g(GridGeometry{-1, -2, 0.1, 4, 3});
  g(1, 2) = 100;
  g(3, 0) = -50;
  const auto msg = grid_to_msg(g, 42);
  OccupancyGrid back;
  std::string err;
  ASSERT_TRUE(grid_from_msg(msg, &back, &err)) << err;
  EXPECT_TRUE(back == g);
  auto bad = msg;
  bad.num_cells = 11;
  EXPECT_FALSE(grid_from_msg(bad, &back, &err));
}

TEST(MapImage, RowZeroIsAtTheBottom) {
  OccupancyGrid g(GridGeometry{0, 0, 0.05, 3, 2});
  g(0, 0) = 127;
  g(2, 1) = -127;
  const cv::Mat img = map_to_gray(g);
  EXPECT_EQ(img.at<uint8_t>(1, 0), 0);    // (0,0) bottom-left: black
  EXPECT_EQ(img.at<uint8_t>(0, 2), 254);  // (2,1) top-right: white
  EXPECT_EQ(img.at<uint8_t>(0, 0), 127);  // unknown: grey
}
