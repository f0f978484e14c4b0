#pragma once
// THE nearest-cell search: the cell nearest to a point that passes a test (free, safe, traversable),
// within a radius. Used to seed a flood from a start that lies in a wall, to move a goal search or a
// plan off a start that drift put inside an obstacle margin.
#include <cmath>

#include "common/grid_geometry.hpp"

namespace botlab {

// Which of equally near cells wins: the first or the last in row-major order.
enum class NearestTie { kFirst, kLast };

// The cell of `geo` whose centre is nearest (Euclidean) to the point (gx, gy) in continuous cell
// coordinates (GridGeometry::world_to_grid_x/y), among the cells with accept(x, y) true whose centre lies
// within radius_cells of it. Of equally near cells, `tie` picks the first or the last in row-major order.
// Returns false (and leaves *out) when there is none. accept is called only for cells inside the grid that
// could win. The window is scanned row by row (no allocation).
template <class Accept>
bool nearest_cell(const GridGeometry& geo, double gx, double gy, double radius_cells, Accept&& accept,
                  CellIndex* out, NearestTie tie = NearestTie::kFirst) {
  if (!(radius_cells >= 0)) return false;
  // Centres x + 0.5 within radius_cells of gx, clipped to the grid.
  const double lo_x = std::ceil(gx - 0.5 - radius_cells), hi_x = std::floor(gx - 0.5 + radius_cells);
  const double lo_y = std::ceil(gy - 0.5 - radius_cells), hi_y = std::floor(gy - 0.5 + radius_cells);
  if (hi_x < 0 || hi_y < 0 || lo_x >= geo.width || lo_y >= geo.height) return false;
  const int x0 = lo_x < 0 ? 0 : static_cast<int>(lo_x), y0 = lo_y < 0 ? 0 : static_cast<int>(lo_y);
  const int x1 = hi_x >= geo.width ? geo.width - 1 : static_cast<int>(hi_x);
  const int y1 = hi_y >= geo.height ? geo.height - 1 : static_cast<int>(hi_y);
  double best = radius_cells * radius_cells;
  bool found = false;
  const bool first_wins = tie == NearestTie::kFirst;
  for (int y = y0; y <= y1; ++y) {
    const double ey = y + 0.5 - gy;
    for (int x = x0; x <= x1; ++x) {
      const double ex = x + 0.5 - gx, d2 = ex * ex + ey * ey;
      if (d2 > best || (first_wins && found && d2 >= best) || !accept(x, y)) continue;
      best = d2;
      *out = {x, y};
      found = true;
    }
  }
  return found;
}

// The same search around the centre of cell c (an integer radius in cells gives exact distances).
template <class Accept>
bool nearest_cell(const GridGeometry& geo, CellIndex c, double radius_cells, Accept&& accept, CellIndex* out,
                  NearestTie tie = NearestTie::kFirst) {
  return nearest_cell(geo, c.x + 0.5, c.y + 0.5, radius_cells, accept, out, tie);
}

}  // namespace botlab
