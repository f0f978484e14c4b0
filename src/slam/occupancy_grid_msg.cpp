#include "slam/occupancy_grid_msg.hpp"

#include <cmath>

#include "slam/map_file.hpp"

namespace botlab {

occupancy_grid_t grid_to_msg(const OccupancyGrid& grid, int64_t utime) {
  occupancy_grid_t m;
  const auto& g = grid.geometry();
  m.utime = utime;
  m.origin_x = static_cast<float>(g.origin_x);
  m.origin_y = static_cast<float>(g.origin_y);
  m.meters_per_cell = static_cast<float>(g.meters_per_cell);
  m.width = g.width;
  m.height = g.height;
  m.num_cells = static_cast<int32_t>(grid.num_cells());
  m.cells = grid.cells();
  return m;
}

bool grid_from_msg(const occupancy_grid_t& m, OccupancyGrid* out, std::string* error) {
  auto bad = [&](const std::string& what) {
    if (error) *error = "occupancy_grid_t: " + what;
    return false;
  };
  if (m.width <= 0 || m.height <= 0 || m.width > kMaxMapSide || m.height > kMaxMapSide)
    return bad("size " + std::to_string(m.width) + " x " + std::to_string(m.height) + " out of range");
  if (static_cast<int64_t>(m.width) * m.height != m.num_cells || m.cells.size() != static_cast<size_t>(m.num_cells))
    return bad("num_cells does not equal width x height");
  if (!std::isfinite(m.origin_x) || !std::isfinite(m.origin_y)) return bad("origin is not finite");
  // The wire carries floats: round to the micrometre so 0.05f reads back as 0.05.
  auto um = [](float v) { return std::round(static_cast<double>(v) * 1e6) / 1e6; };
  const double res = um(m.meters_per_cell);
  // The .map reader's bounds; also refuses inf, NaN and sizes that round to 0 (a division by zero later).
  if (!(res > 0.0 && res <= 100.0)) return bad("meters_per_cell " + std::to_string(m.meters_per_cell) +
                                               " is not in (0, 100]");
  GridGeometry g{um(m.origin_x), um(m.origin_y), res, m.width, m.height};
  *out = OccupancyGrid(g);
  out->cells() = m.cells;
  for (auto& c : out->cells()) c = c < kLogOddsMin ? kLogOddsMin : c;
  return true;
}

}  // namespace botlab
