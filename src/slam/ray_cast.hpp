#pragma once
// Integer ray stepping over grid cells (Bresenham's line algorithm), used by mapping to visit the cells
// a beam passes through. Pure integer arithmetic, no allocation: the caller gets each cell in order.
#include <cstdlib>

#include "common/grid_geometry.hpp"

namespace botlab {

// Visits the cells of the 8-connected Bresenham line from `from` to `to`, in order, starting with
// `from`. The last cell visited is `to` when include_end is true; otherwise the line stops just before
// it. visit(x, y) returns false to stop early. Returns the number of cells visited.
template <class Visit>
int bresenham(CellIndex from, CellIndex to, bool include_end, Visit&& visit) {
  const int dx = std::abs(to.x - from.x);
  const int dy = -std::abs(to.y - from.y);
  const int sx = from.x < to.x ? 1 : -1;
  const int sy = from.y < to.y ? 1 : -1;
  int err = dx + dy;  // the error term of both axes together (the all-octant form of the algorithm)
  int x = from.x, y = from.y;
  int n = 0;
  for (;;) {
    const bool at_end = x == to.x && y == to.y;
    if (at_end && !include_end) return n;
    ++n;
    if (!visit(x, y) || at_end) return n;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sy;
    }
  }
}

}  // namespace botlab
