#include <gtest/gtest.h>

#include "botgui/draw.hpp"
#include "botgui/state_model.hpp"
#include "slam/occupancy_grid_msg.hpp"

using namespace botlab;
using namespace botlab::gui;

namespace {
// A 4 m x 4 m free room with a wall along x = 1 m (cells 30..31).
StateModel room() {
  StateModel m;
  OccupancyGrid g(GridGeometry{-2.0, -2.0, 0.05, 80, 80}, -100);
  for (int y = 10; y < 70; ++y) g(60, y) = g(61, y) = 120;
  m.on_map(grid_to_msg(g, 1));
  for (int i = 0; i <= 100; ++i) {
    pose_xyt_t p{};
    p.utime = 1000 * i;
    p.x = static_cast<float>(-1.0 + 0.015 * i);
    p.y = -0.5f;
    m.on_pose(PoseSource::kTrue, p);
    p.y = 0.5f;
    m.on_pose(PoseSource::kSlam, p);
  }
  return m;
}
bool near_color(const cv::Vec3b& px, const cv::Scalar& c, int tol) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(px[k] - static_cast<int>(c[k])) > tol) return false;
  }
  return true;
}
}  // namespace

TEST(Draw, CanvasSizeForWidthKeepsTheMapViewSquare) {
  const DrawStyle st;
  const cv::Size s = canvas_size_for_width(900, st);
  const CanvasLayout l = canvas_layout(s, st);
  EXPECT_EQ(s.width, 900);
  EXPECT_EQ(l.viewport.width, l.viewport.height);
  EXPECT_EQ(l.status.y + l.status.height, s.height);
}

TEST(Draw, DrawsWallsTracesAndPanelWhereTheViewSaysSo) {
  StateModel m = room();
  Renderer r;
  const cv::Size size = canvas_size_for_width(800, r.style());
  ViewTransform v = fitted_view(m.state(), size, r.style(), true, false);
  cv::Mat canvas(size, CV_8UC3);
  r.draw(m.state(), v, Layers{}, Cursor{}, &canvas);
  ASSERT_EQ(canvas.size(), size);
  // The wall's centre, x = 1.05 m, y = 0.
  const int wx = static_cast<int>(v.world_to_pixel_x(1.05)), wy = static_cast<int>(v.world_to_pixel_y(0.0));
  EXPECT_LT(canvas.at<cv::Vec3b>(wy, wx)[0], 20);
  // Free space is white, outside the map is the darker grey.
  const int fx = static_cast<int>(v.world_to_pixel_x(-1.5)), fy = static_cast<int>(v.world_to_pixel_y(1.5));
  EXPECT_GT(canvas.at<cv::Vec3b>(fy, fx)[0], 200);
  // The TRUE_POSE trace at y = -0.5 m, x = -0.7 m is red; the SLAM trace at y = 0.5 m blue.
  const int tx = static_cast<int>(v.world_to_pixel_x(-0.7));
  EXPECT_TRUE(near_color(canvas.at<cv::Vec3b>(static_cast<int>(v.world_to_pixel_y(-0.5)), tx), color::kTrue, 40));
  EXPECT_TRUE(near_color(canvas.at<cv::Vec3b>(static_cast<int>(v.world_to_pixel_y(0.5)), tx), color::kSlam, 40));
  // The side panel has its background colour at the right edge.
  EXPECT_TRUE(near_color(canvas.at<cv::Vec3b>(5, size.width - 3), color::kPanel, 2));
}

TEST(Draw, LayersTurnOff) {
  StateModel m = room();
  Renderer r;
  const cv::Size size = canvas_size_for_width(800, r.style());
  ViewTransform v = fitted_view(m.state(), size, r.style(), true, false);
  Layers off;
  off.map = off.trace_true = false;
  cv::Mat canvas(size, CV_8UC3);
  r.draw(m.state(), v, off, Cursor{}, &canvas);
  const int wx = static_cast<int>(v.world_to_pixel_x(1.05)), wy = static_cast<int>(v.world_to_pixel_y(0.0));
  EXPECT_GT(canvas.at<cv::Vec3b>(wy, wx)[0], 100);  // the wall is gone
  const int tx = static_cast<int>(v.world_to_pixel_x(-0.7)), ty = static_cast<int>(v.world_to_pixel_y(-0.5));
  EXPECT_FALSE(near_color(canvas.at<cv::Vec3b>(ty, tx), color::kTrue, 40));
}

TEST(Draw, DistanceOverlayTintsCellsNearWallsOnly) {
  StateModel m = room();
  Renderer r;
  const cv::Size size = canvas_size_for_width(800, r.style());
  ViewTransform v = fitted_view(m.state(), size, r.style(), true, false);
  Layers l;
  l.distances = true;
  cv::Mat canvas(size, CV_8UC3);
  r.draw(m.state(), v, l, Cursor{}, &canvas);
  const int ny = static_cast<int>(v.world_to_pixel_y(0.0));
  const cv::Vec3b near_wall = canvas.at<cv::Vec3b>(ny, static_cast<int>(v.world_to_pixel_x(0.92)));
  const cv::Vec3b far_away = canvas.at<cv::Vec3b>(ny, static_cast<int>(v.world_to_pixel_x(-1.5)));
  EXPECT_GT(near_wall[2] - near_wall[0], 60);  // reddish
  EXPECT_GT(far_away[0], 200);                 // still white
}

TEST(Draw, RendersAnEmptyStateWithoutCrashing) {
  GuiState empty;
  Renderer r;
  cv::Mat canvas;
  r.draw(empty, fitted_view(empty, {400, 300}, r.style(), false, false), Layers{}, Cursor{true, 10, 10}, &canvas);
  EXPECT_FALSE(canvas.empty());
}
