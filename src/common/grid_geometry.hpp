#pragma once
// THE grid <-> world index conversion. Cell (x, y) covers [origin + x*res, origin + (x+1)*res) on each
// axis; row 0 is the lowest y; cells are stored row-major, index = y * width + x.
#include <cmath>
#include <cstddef>

namespace botlab {

struct CellIndex {
  int x = 0;
  int y = 0;
  bool operator==(const CellIndex& o) const { return x == o.x && y == o.y; }
  bool operator!=(const CellIndex& o) const { return !(*this == o); }
};

struct GridGeometry {
  double origin_x = 0.0;
  double origin_y = 0.0;
  double meters_per_cell = 0.05;
  int width = 0;
  int height = 0;

  std::size_t num_cells() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  bool contains(CellIndex c) const { return contains(c.x, c.y); }
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width + x; }
  std::size_t index(CellIndex c) const { return index(c.x, c.y); }
  CellIndex cell_of_index(std::size_t i) const {
    return {static_cast<int>(i % width), static_cast<int>(i / width)};
  }
  // The cell containing a world point (may lie outside the grid: check contains()).
  CellIndex world_to_cell(double wx, double wy) const {
    return {static_cast<int>(std::floor((wx - origin_x) / meters_per_cell)),
            static_cast<int>(std::floor((wy - origin_y) / meters_per_cell))};
  }
  // Continuous cell coordinates (cell units, origin at the grid corner).
  double world_to_grid_x(double wx) const { return (wx - origin_x) / meters_per_cell; }
  double world_to_grid_y(double wy) const { return (wy - origin_y) / meters_per_cell; }
  // The world position of a cell's centre.
  double cell_center_x(int x) const { return origin_x + (x + 0.5) * meters_per_cell; }
  double cell_center_y(int y) const { return origin_y + (y + 0.5) * meters_per_cell; }
  double width_m() const { return width * meters_per_cell; }
  double height_m() const { return height * meters_per_cell; }
};

}  // namespace botlab
