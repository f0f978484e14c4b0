#pragma once
// THE grid cell traversal: which cells a line crosses, visited in order, allocation-free.
//
// Two stepping rules, for two needs:
// - bresenham(): integer cell to cell, one cell per step of the major axis (8-connected, Bresenham 1965).
//   Mapping casts every beam with it: integer arithmetic only, and one cell per column keeps a beam from
//   clearing the cells beside its line.
// - traverse_cells() / traverse_ray(): the exact traversal of a continuous ray (Amanatides and Woo 1987):
//   every cell the ray passes through, with the ray parameter at which it enters each. The rule at an
//   exact lattice corner is a parameter: kBothSides (a supercover: both cells beside the corner count as
//   crossed, for clearance tests that must not slip between two cells) or kOneSide (one 4-connected chain,
//   a tie steps y: a beam that stops at the first wall it enters, as the simulator's lidar).
//   for_each_cell_on_segment() is its form for a segment in world coordinates.
#include <cmath>
#include <cstdlib>
#include <limits>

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

enum class LatticeCorner {
  kBothSides,  // through an exact corner, both side cells are visited, then the diagonal cell
  kOneSide,    // a tie between the axes steps y: one 4-connected chain of cells
};

namespace detail {
// The one stepping loop of traverse_cells and traverse_ray; kBounded: the step budgets are counted
// (an unbounded ray pays nothing for them).
template <LatticeCorner kCorner, bool kBounded, class Visit>
bool step_cells(double x0, double y0, double dx, double dy, int steps_x, int steps_y, Visit&& visit) {
  int cx = static_cast<int>(std::floor(x0)), cy = static_cast<int>(std::floor(y0));
  if (!visit(cx, cy, 0.0)) return false;
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // t per cell along each axis, and the t at which the next vertical / horizontal cell border is crossed.
  const double tdx = dx != 0 ? 1.0 / std::fabs(dx) : kInf, tdy = dy != 0 ? 1.0 / std::fabs(dy) : kInf;
  double tx = dx > 0 ? (cx + 1 - x0) * tdx : (dx < 0 ? (x0 - cx) * tdx : kInf);
  double ty = dy > 0 ? (cy + 1 - y0) * tdy : (dy < 0 ? (y0 - cy) * tdy : kInf);
  const auto x_left = [&steps_x] { return !kBounded || steps_x > 0; };
  const auto y_left = [&steps_y] { return !kBounded || steps_y > 0; };
  while (x_left() || y_left()) {
    double t;
    if constexpr (kCorner == LatticeCorner::kBothSides) {
      // Crossings this close in t are one lattice corner (rounding in the border times, not geometry).
      constexpr double kCornerEps = 1e-9;
      if (x_left() && y_left() && std::fabs(tx - ty) < kCornerEps) {
        t = tx;
        if (!visit(cx + sx, cy, t) || !visit(cx, cy + sy, t)) return false;
        cx += sx, cy += sy, tx += tdx, ty += tdy;
        if constexpr (kBounded) --steps_x, --steps_y;
        if (!visit(cx, cy, t)) return false;
        continue;
      }
    }
    if (!y_left() || (x_left() && tx < ty)) {
      t = tx;
      cx += sx, tx += tdx;
      if constexpr (kBounded) --steps_x;
    } else {
      t = ty;
      cy += sy, ty += tdy;
      if constexpr (kBounded) --steps_y;
    }
    if (!visit(cx, cy, t)) return false;
  }
  return true;
}
}  // namespace detail

// Visits the cells crossed by the ray p(t) = (x0, y0) + t (dx, dy), in continuous cell coordinates
// (GridGeometry::world_to_grid_x/y), in the order of t: first the cell containing (x0, y0) with t = 0,
// then each next cell with the t at which the ray enters it (in units of |(dx, dy)|); kCorner is the rule
// at an exact lattice corner. At most steps_x steps along x and steps_y along y are taken. visit(x, y, t)
// returns false to stop. Returns false when stopped by visit. Cells may lie outside any grid (visit checks).
template <LatticeCorner kCorner, class Visit>
bool traverse_cells(double x0, double y0, double dx, double dy, int steps_x, int steps_y, Visit&& visit) {
  return detail::step_cells<kCorner, true>(x0, y0, dx, dy, steps_x, steps_y, visit);
}

// The same without step budgets: the ray goes on until visit stops it (leaving the grid, past a range).
template <LatticeCorner kCorner, class Visit>
void traverse_ray(double x0, double y0, double dx, double dy, Visit&& visit) {
  detail::step_cells<kCorner, false>(x0, y0, dx, dy, 0, 0, visit);
}

// Calls visit(x, y) for every cell the segment a-b (world coordinates) passes through, in order, from
// a's cell to b's, both sides of an exact lattice corner included, until visit returns false. Returns
// false when stopped. Cells may lie outside the grid (visit must check); the points must be finite and
// within a few billion cells of the grid.
template <class Visit>
bool for_each_cell_on_segment(const GridGeometry& geo, double ax, double ay, double bx, double by, Visit&& visit) {
  const double x0 = geo.world_to_grid_x(ax), y0 = geo.world_to_grid_y(ay);
  const double x1 = geo.world_to_grid_x(bx), y1 = geo.world_to_grid_y(by);
  // The number of steps on each axis is fixed by the end cell, so the walk always ends there.
  const int steps_x = std::abs(static_cast<int>(std::floor(x1)) - static_cast<int>(std::floor(x0)));
  const int steps_y = std::abs(static_cast<int>(std::floor(y1)) - static_cast<int>(std::floor(y0)));
  return traverse_cells<LatticeCorner::kBothSides>(x0, y0, x1 - x0, y1 - y0, steps_x, steps_y,
                                                  [&visit](int x, int y, double) { return visit(x, y); });
}

}  // namespace botlab
