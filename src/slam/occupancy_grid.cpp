#include "slam/occupancy_grid.hpp"

#include <cmath>

namespace botlab {

OccupancyGrid OccupancyGrid::centered(double width_m, double height_m, double meters_per_cell) {
  GridGeometry g;
  g.meters_per_cell = meters_per_cell;
  g.width = static_cast<int>(std::lround(width_m / meters_per_cell));
  g.height = static_cast<int>(std::lround(height_m / meters_per_cell));
  g.origin_x = -0.5 * g.width * meters_per_cell;
  g.origin_y = -0.5 * g.height * meters_per_cell;
  return OccupancyGrid(g);
}

bool OccupancyGrid::operator==(const OccupancyGrid& o) const {
  const auto& a = geometry_;
  const auto& b = o.geometry_;
  return a.width == b.width && a.height == b.height && a.origin_x == b.origin_x && a.origin_y == b.origin_y &&
         a.meters_per_cell == b.meters_per_cell && cells_ == o.cells_;
}

}  // namespace botlab
