#include <gtest/gtest.h>

#include <random>

#include "botgui/view_transform.hpp"

using namespace botlab::gui;

TEST(ViewTransform, CentreMapsToViewportCentreAndYPointsDown) {
  const ViewTransform v(800, 600, 1.0, 2.0, 100.0);
  EXPECT_DOUBLE_EQ(v.world_to_pixel_x(1.0), 400.0);
  EXPECT_DOUBLE_EQ(v.world_to_pixel_y(2.0), 300.0);
  EXPECT_DOUBLE_EQ(v.world_to_pixel_x(2.0), 500.0);   // +1 m in x: 100 px right
  EXPECT_DOUBLE_EQ(v.world_to_pixel_y(3.0), 200.0);   // +1 m in y: 100 px up
}

TEST(ViewTransform, PixelToWorldInvertsWorldToPixel) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  const ViewTransform v(640, 480, 0.3, -1.2, 37.5);
  for (int i = 0; i < 100; ++i) {
    const double x = u(rng), y = u(rng);
    EXPECT_NEAR(v.pixel_to_world_x(v.world_to_pixel_x(x)), x, 1e-9);
    EXPECT_NEAR(v.pixel_to_world_y(v.world_to_pixel_y(y)), y, 1e-9);
  }
}

TEST(ViewTransform, ZoomKeepsThePointUnderTheCursor) {
  ViewTransform v(800, 600, 0.0, 0.0, 50.0);
  const double px = 123.0, py = 456.0;
  const double wx = v.pixel_to_world_x(px), wy = v.pixel_to_world_y(py);
  v.zoom_at(px, py, 2.0);
  EXPECT_DOUBLE_EQ(v.pixels_per_meter(), 100.0);
  EXPECT_NEAR(v.world_to_pixel_x(wx), px, 1e-9);
  EXPECT_NEAR(v.world_to_pixel_y(wy), py, 1e-9);
}

TEST(ViewTransform, ZoomIsClampedToTheLimits) {
  ViewTransform v(800, 600, 0.0, 0.0, 50.0, ViewLimits{10.0, 200.0});
  v.zoom_at(400, 300, 1000.0);
  EXPECT_DOUBLE_EQ(v.pixels_per_meter(), 200.0);
  v.zoom_at(400, 300, 1e-6);
  EXPECT_DOUBLE_EQ(v.pixels_per_meter(), 10.0);
  v.zoom_at(400, 300, -1.0);  // ignored
  EXPECT_DOUBLE_EQ(v.pixels_per_meter(), 10.0);
}

TEST(ViewTransform, PanMovesTheWorldWithTheDrag) {
  ViewTransform v(800, 600, 0.0, 0.0, 100.0);
  const double before_x = v.world_to_pixel_x(1.0), before_y = v.world_to_pixel_y(1.0);
  v.pan_pixels(30.0, -20.0);
  EXPECT_NEAR(v.world_to_pixel_x(1.0), before_x + 30.0, 1e-9);
  EXPECT_NEAR(v.world_to_pixel_y(1.0), before_y - 20.0, 1e-9);
}

TEST(ViewTransform, FitShowsTheWholeRectangleCentred) {
  ViewTransform v(800, 400, 0.0, 0.0, 1.0);
  v.fit({-1.0, 0.0, 3.0, 4.0}, 0.0);  // 4 m x 4 m into 800 x 400: height limits, 100 px/m
  EXPECT_DOUBLE_EQ(v.pixels_per_meter(), 100.0);
  EXPECT_DOUBLE_EQ(v.center_x(), 1.0);
  EXPECT_DOUBLE_EQ(v.center_y(), 2.0);
  EXPECT_NEAR(v.world_to_pixel_y(4.0), 0.0, 1e-9);
  EXPECT_NEAR(v.world_to_pixel_y(0.0), 400.0, 1e-9);
  const ViewTransform before = v;
  v.fit({1.0, 1.0, 1.0, 2.0});  // degenerate: ignored
  EXPECT_DOUBLE_EQ(v.pixels_per_meter(), before.pixels_per_meter());
}
