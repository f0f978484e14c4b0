#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/world_file.hpp"
#include "slam/map_file.hpp"

namespace botlab {

World::World(const GridGeometry& geometry, std::vector<uint8_t> walls)
    : geometry_(geometry), walls_(std::move(walls)) {
  if (walls_.size() != geometry_.num_cells()) throw std::invalid_argument("World: wall array does not match the grid");
}

World World::from_grid(const OccupancyGrid& grid) {
  std::vector<uint8_t> walls(grid.num_cells());
  for (std::size_t i = 0; i < walls.size(); ++i) walls[i] = grid.at_index(i) > 0 ? 1 : 0;
  return World(grid.geometry(), std::move(walls));
}

std::size_t World::wall_count() const {
  return static_cast<std::size_t>(std::count_if(walls_.begin(), walls_.end(), [](uint8_t w) { return w != 0; }));
}

OccupancyGrid World::ground_truth() const {
  OccupancyGrid g(geometry_, kLogOddsMin);
  for (std::size_t i = 0; i < walls_.size(); ++i)
    if (walls_[i]) g.cells()[i] = kLogOddsMax;
  return g;
}

double World::cast_ray(double x, double y, double dx, double dy, double max_range) const {
  const double res = geometry_.meters_per_cell;
  const double gx = geometry_.world_to_grid_x(x), gy = geometry_.world_to_grid_y(y);
  int cx = static_cast<int>(std::floor(gx)), cy = static_cast<int>(std::floor(gy));
  if (!geometry_.contains(cx, cy)) return -1.0;
  if (walls_[geometry_.index(cx, cy)]) return 0.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // t is measured in cells along the ray; t_max_* is where the ray crosses the next x / y cell boundary.
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const double t_delta_x = dx != 0 ? 1.0 / std::abs(dx) : kInf;
  const double t_delta_y = dy != 0 ? 1.0 / std::abs(dy) : kInf;
  double t_max_x = dx > 0 ? (cx + 1 - gx) * t_delta_x : (dx < 0 ? (gx - cx) * t_delta_x : kInf);
  double t_max_y = dy > 0 ? (cy + 1 - gy) * t_delta_y : (dy < 0 ? (gy - cy) * t_delta_y : kInf);
  const double t_limit = max_range / res;
  const int w = geometry_.width, h = geometry_.height;
  while (true) {
    double t;
    if (t_max_x < t_max_y) {
      t = t_max_x;
      cx += step_x;
      t_max_x += t_delta_x;
      if (cx < 0 || cx >= w) return -1.0;
    } else {
      t = t_max_y;
      cy += step_y;
      t_max_y += t_delta_y;
      if (cy < 0 || cy >= h) return -1.0;
    }
    if (t > t_limit) return -1.0;
    if (walls_[static_cast<std::size_t>(cy) * w + cx]) return t * res;
  }
}

bool World::disc_collides(double x, double y, double radius) const {
  const double res = geometry_.meters_per_cell;
  const CellIndex lo = geometry_.world_to_cell(x - radius, y - radius);
  const CellIndex hi = geometry_.world_to_cell(x + radius, y + radius);
  const double r2 = radius * radius;
  for (int cy = lo.y; cy <= hi.y; ++cy) {
    for (int cx = lo.x; cx <= hi.x; ++cx) {
      if (!geometry_.contains(cx, cy)) return true;
      if (!walls_[geometry_.index(cx, cy)]) continue;
      // Closest point of the cell square to the disc centre.
      const double x0 = geometry_.origin_x + cx * res, y0 = geometry_.origin_y + cy * res;
      const double px = std::clamp(x, x0, x0 + res), py = std::clamp(y, y0, y0 + res);
      if ((px - x) * (px - x) + (py - y) * (py - y) < r2) return true;
    }
  }
  return false;
}

World load_world(const std::string& path) {
  const std::string ext = ".map";
  if (path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0)
    return World::from_grid(load_map(path));
  return load_world_file(path);
}

}  // namespace botlab
