#pragma once
// Test helpers: small hand-built and seeded random grids for the planning tests.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "slam/occupancy_grid.hpp"

namespace botlab {
namespace test {

constexpr int8_t kFreeCell = -100, kOccCell = 100, kUnknownCell = 0;

// A grid from rows of characters, the first string being the TOP row (as drawn): '#' occupied,
// '.' free, '?' unknown. Cell (0, 0) is the bottom-left character; origin (0, 0), 5 cm cells.
inline OccupancyGrid grid_from_rows(const std::vector<std::string>& rows, double res = 0.05) {
  GridGeometry g;
  g.width = static_cast<int>(rows.at(0).size());
  g.height = static_cast<int>(rows.size());
  g.meters_per_cell = res;
  OccupancyGrid grid(g, kFreeCell);
  for (int r = 0; r < g.height; ++r) {
    const int y = g.height - 1 - r;
    for (int x = 0; x < g.width; ++x) {
      const char c = rows[r].at(x);
      grid(x, y) = c == '#' ? kOccCell : (c == '?' ? kUnknownCell : kFreeCell);
    }
  }
  return grid;
}

inline OccupancyGrid free_grid(int w, int h, double res = 0.05) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.meters_per_cell = res;
  return OccupancyGrid(g, kFreeCell);
}

// A seeded random clutter map: each cell occupied with probability p_cell, plus n_blocks random
// rectangles of up to max_block cells a side.
inline OccupancyGrid random_grid(int w, int h, double p_cell, int n_blocks, int max_block, uint32_t seed,
                                 double res = 0.05) {
  std::mt19937 rng(seed);
  OccupancyGrid grid = free_grid(w, h, res);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (u(rng) < p_cell) grid(x, y) = kOccCell;
  std::uniform_int_distribution<int> ux(0, w - 1), uy(0, h - 1), us(1, max_block);
  for (int b = 0; b < n_blocks; ++b) {
    const int x0 = ux(rng), y0 = uy(rng), bw = us(rng), bh = us(rng);
    for (int y = y0; y < std::min(h, y0 + bh); ++y)
      for (int x = x0; x < std::min(w, x0 + bw); ++x) grid(x, y) = kOccCell;
  }
  return grid;
}

// The world position of a cell's centre.
inline double cx(const OccupancyGrid& g, int x) { return g.geometry().cell_center_x(x); }
inline double cy(const OccupancyGrid& g, int y) { return g.geometry().cell_center_y(y); }

}  // namespace test
}  // namespace botlab
