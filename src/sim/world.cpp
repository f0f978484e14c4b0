#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/grid_traversal.hpp"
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
  const double t_limit = std::max(0.0, max_range / res);  // t is measured in cells along the unit direction
  const unsigned w = static_cast<unsigned>(geometry_.width), h = static_cast<unsigned>(geometry_.height);
  double range = -1.0;
  // The start cell comes with t = 0: inside a wall gives 0. Leaving the grid or the range: no wall (-1).
  auto visit = [&](int cx, int cy, double t) {
    if (static_cast<unsigned>(cx) >= w || static_cast<unsigned>(cy) >= h || t > t_limit) return false;
    if (!walls_[static_cast<std::size_t>(cy) * w + cx]) return true;
    range = t * res;
    return false;
  };
  traverse_ray<LatticeCorner::kOneSide>(geometry_.world_to_grid_x(x), geometry_.world_to_grid_y(y), dx, dy, visit);
  return range;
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
