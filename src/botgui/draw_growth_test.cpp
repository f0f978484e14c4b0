// botgui follows a map whose origin and size change between messages (a growing SLAM map): cells are
// drawn at their world positions (the cached map image is rebuilt for the new grid), and the frontier
// cells follow the new grid.
#include <gtest/gtest.h>

#include <cmath>

#include "botgui/draw.hpp"
#include "botgui/state_model.hpp"
#include "slam/occupancy_grid_msg.hpp"

using namespace botlab;
using namespace botlab::gui;

namespace {

// A 4 m x 4 m free room (corner at (-2, -2)) with a wall at x = 1.0-1.1 m.
OccupancyGrid first_map() {
  OccupancyGrid g(GridGeometry{-2.0, -2.0, 0.05, 80, 80}, -100);
  for (int y = 10; y < 70; ++y) g(60, y) = g(61, y) = 120;
  return g;
}

// The same room after growth (new origin and size), the new part free with a second wall at x = 3.5 m.
OccupancyGrid grown_map() {
  OccupancyGrid g = first_map();
  EXPECT_TRUE(g.grow_to_include(-3.3, -2.0, 4.4, 3.1, 20, 1u << 22));
  const GridGeometry& ng = g.geometry();
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const double wx = ng.cell_center_x(x);
      if (wx > 2.0 && g(x, y) == 0) g(x, y) = std::fabs(wx - 3.525) < 0.05 ? 120 : -100;
    }
  return g;
}

bool dark(const cv::Mat& canvas, const ViewTransform& v, double wx, double wy) {
  const int px = static_cast<int>(v.world_to_pixel_x(wx)), py = static_cast<int>(v.world_to_pixel_y(wy));
  return canvas.at<cv::Vec3b>(py, px)[0] < 40;
}

}  // namespace

TEST(DrawGrowingMap, CellsStayAtTheirWorldPositionWhenTheMapsOriginAndSizeChange) {
  StateModel m;
  m.on_map(grid_to_msg(first_map(), 1));
  Renderer r;
  const cv::Size size = canvas_size_for_width(800, r.style());
  // A view framing a fixed world rectangle (as after the user panned and zoomed): it does not move.
  const ViewTransform v = fitted_view(m.state(), size, r.style(), true, false);
  cv::Mat canvas(size, CV_8UC3);
  r.draw(m.state(), v, Layers{}, Cursor{}, &canvas);
  EXPECT_TRUE(dark(canvas, v, 1.05, 0.0));

  const OccupancyGrid g2 = grown_map();
  ASSERT_NE(g2.geometry().origin_x, -2.0);
  ASSERT_NE(g2.width(), 80);
  m.on_map(grid_to_msg(g2, 2));
  ASSERT_TRUE(m.state().map);
  EXPECT_EQ(m.state().map->geometry().origin_x, g2.geometry().origin_x);
  EXPECT_EQ(m.state().map->width(), g2.width());
  r.draw(m.state(), v, Layers{}, Cursor{}, &canvas);
  // The old wall is where it was on screen; free space next to it is still free.
  EXPECT_TRUE(dark(canvas, v, 1.05, 0.0));
  EXPECT_FALSE(dark(canvas, v, 0.5, 0.0));
  // The whole grown map framed: the new wall shows at its world position too.
  const ViewTransform whole = fitted_view(m.state(), size, r.style(), true, false);
  r.draw(m.state(), whole, Layers{}, Cursor{}, &canvas);
  EXPECT_TRUE(dark(canvas, whole, 1.05, 0.0));
  EXPECT_TRUE(dark(canvas, whole, 3.525, 0.0));
  EXPECT_FALSE(dark(canvas, whole, 2.5, 0.0));
  const WorldRect b = map_bounds(m.state());
  EXPECT_NEAR(b.min_x, g2.geometry().origin_x, 1e-9);
  EXPECT_NEAR(b.max_x, g2.geometry().origin_x + g2.geometry().width_m(), 1e-9);
  // Frontier cells are cells of the new grid: free, next to the unknown (left of x = -2, above y = 2).
  ASSERT_FALSE(m.state().frontier_cells.empty());
  for (const CellIndex& c : m.state().frontier_cells) {
    ASSERT_TRUE(g2.contains(c.x, c.y));
    EXPECT_TRUE(g2.is_free(c.x, c.y));
  }
}
