#include "slam/occupancy_grid.hpp"

#include <algorithm>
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

namespace {

int64_t floor_div(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// The span [lo, hi) of cells along one axis, relative to the current origin, after growing to hold cells
// need_lo..need_hi (relative too) by whole blocks; size is the current cell count.
void grow_axis(int64_t need_lo, int64_t need_hi, int64_t size, int64_t block, int64_t* lo, int64_t* hi) {
  *lo = need_lo < 0 ? -((-need_lo + block - 1) / block) * block : 0;
  *hi = need_hi >= size ? size + ((need_hi - size + 1 + block - 1) / block) * block : size;
}

// origin - cells * res, kept on the resolution lattice when the origin is on it (no drift over growths).
double shifted_origin(double origin, int64_t cells, double res) {
  const double on_lattice = std::round(origin / res);
  if (std::fabs(origin / res - on_lattice) < 1e-6) return (on_lattice - static_cast<double>(cells)) * res;
  return origin - static_cast<double>(cells) * res;
}

}  // namespace

bool OccupancyGrid::grow_to_include(double min_x, double min_y, double max_x, double max_y, int block_cells,
                                    std::size_t max_cells) {
  if (!(std::isfinite(min_x) && std::isfinite(min_y) && std::isfinite(max_x) && std::isfinite(max_y))) return false;
  if (block_cells <= 0 || !(geometry_.meters_per_cell > 0.0)) return false;
  const double res = geometry_.meters_per_cell;
  // Coordinates far beyond any grid we could hold would overflow the cell arithmetic: refuse them first.
  const double limit = 1e12 * res;
  if (std::fabs(min_x) > limit || std::fabs(max_x) > limit || std::fabs(min_y) > limit || std::fabs(max_y) > limit)
    return false;
  const int64_t block = block_cells;
  GridGeometry g = geometry_;
  int64_t x0, x1, y0, y1;  // the new span in cells relative to the current origin
  if (num_cells() == 0) {
    // Lattice cells (world origin), snapped outward to whole blocks.
    const auto cell = [res](double w) { return static_cast<int64_t>(std::floor(w / res)); };
    const int64_t cx0 = cell(min_x), cx1 = cell(max_x), cy0 = cell(min_y), cy1 = cell(max_y);
    const int64_t bx0 = floor_div(cx0, block) * block, bx1 = (floor_div(cx1, block) + 1) * block;
    const int64_t by0 = floor_div(cy0, block) * block, by1 = (floor_div(cy1, block) + 1) * block;
    if (static_cast<double>(bx1 - bx0) * static_cast<double>(by1 - by0) > static_cast<double>(max_cells)) return false;
    g.origin_x = static_cast<double>(bx0) * res;
    g.origin_y = static_cast<double>(by0) * res;
    g.width = static_cast<int>(bx1 - bx0);
    g.height = static_cast<int>(by1 - by0);
    *this = OccupancyGrid(g);
    return true;
  }
  const int64_t nx0 = static_cast<int64_t>(std::floor(g.world_to_grid_x(min_x)));
  const int64_t nx1 = static_cast<int64_t>(std::floor(g.world_to_grid_x(max_x)));
  const int64_t ny0 = static_cast<int64_t>(std::floor(g.world_to_grid_y(min_y)));
  const int64_t ny1 = static_cast<int64_t>(std::floor(g.world_to_grid_y(max_y)));
  grow_axis(nx0, nx1, g.width, block, &x0, &x1);
  grow_axis(ny0, ny1, g.height, block, &y0, &y1);
  if (x0 == 0 && y0 == 0 && x1 == g.width && y1 == g.height) return false;
  if (static_cast<double>(x1 - x0) * static_cast<double>(y1 - y0) > static_cast<double>(max_cells)) return false;
  GridGeometry ng = g;
  ng.origin_x = shifted_origin(g.origin_x, -x0, res);
  ng.origin_y = shifted_origin(g.origin_y, -y0, res);
  ng.width = static_cast<int>(x1 - x0);
  ng.height = static_cast<int>(y1 - y0);
  std::vector<int8_t> cells(ng.num_cells(), 0);
  const int dx = static_cast<int>(-x0), dy = static_cast<int>(-y0);
  for (int y = 0; y < g.height; ++y)
    std::copy_n(cells_.data() + g.index(0, y), g.width, cells.data() + ng.index(dx, y + dy));
  geometry_ = ng;
  cells_ = std::move(cells);
  return true;
}

bool OccupancyGrid::operator==(const OccupancyGrid& o) const {
  const auto& a = geometry_;
  const auto& b = o.geometry_;
  return a.width == b.width && a.height == b.height && a.origin_x == b.origin_x && a.origin_y == b.origin_y &&
         a.meters_per_cell == b.meters_per_cell && cells_ == o.cells_;
}

}  // namespace botlab
