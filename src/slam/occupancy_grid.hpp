#pragma once
// The occupancy grid: int8 log-odds per cell in [-127, 127]; 0 = unknown, > 0 occupied, < 0 free.
// A flat row-major array over a GridGeometry (common/grid_geometry.hpp has the index conversion).
#include <cstdint>
#include <vector>

#include "common/grid_geometry.hpp"

namespace botlab {

constexpr int8_t kLogOddsMax = 127;
constexpr int8_t kLogOddsMin = -127;

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  explicit OccupancyGrid(const GridGeometry& geometry, int8_t fill = 0)
      : geometry_(geometry), cells_(geometry.num_cells(), fill) {}
  // A grid of width_m x height_m centred on the world origin (botlab: 10 m x 10 m at 5 cm).
  static OccupancyGrid centered(double width_m, double height_m, double meters_per_cell);

  const GridGeometry& geometry() const { return geometry_; }
  int width() const { return geometry_.width; }
  int height() const { return geometry_.height; }
  double meters_per_cell() const { return geometry_.meters_per_cell; }
  std::size_t num_cells() const { return cells_.size(); }
  bool contains(int x, int y) const { return geometry_.contains(x, y); }

  int8_t operator()(int x, int y) const { return cells_[geometry_.index(x, y)]; }
  int8_t& operator()(int x, int y) { return cells_[geometry_.index(x, y)]; }
  int8_t at_index(std::size_t i) const { return cells_[i]; }
  // Log-odds at (x, y), or 0 (unknown) outside the grid.
  int8_t value_or_unknown(int x, int y) const { return contains(x, y) ? (*this)(x, y) : 0; }

  bool is_occupied(int x, int y) const { return (*this)(x, y) > 0; }
  bool is_free(int x, int y) const { return (*this)(x, y) < 0; }
  bool is_unknown(int x, int y) const { return (*this)(x, y) == 0; }

  std::vector<int8_t>& cells() { return cells_; }
  const std::vector<int8_t>& cells() const { return cells_; }

  bool operator==(const OccupancyGrid& o) const;

  // Grows the grid so that the world box [min_x, max_x] x [min_y, max_y] lies inside it, by whole blocks
  // of block_cells cells on each side that needs it (growth is rare and its copy amortised); every cell
  // keeps its world position and value, new cells are unknown. An empty grid (no cells) becomes the
  // blocks of a lattice anchored at the world origin that cover the box, so grids grown from the same
  // resolution and block size share cell boundaries. Refuses (returns false, grid unchanged) a box that is
  // not finite or would need more than max_cells cells; returns true when the grid grew.
  bool grow_to_include(double min_x, double min_y, double max_x, double max_y, int block_cells,
                       std::size_t max_cells);

 private:
  GridGeometry geometry_;
  std::vector<int8_t> cells_;
};

// Adds delta to a log-odds value, saturating at [-127, 127] (never wraps).
inline int8_t saturating_add(int8_t v, int delta) {
  const int r = static_cast<int>(v) + delta;
  return static_cast<int8_t>(r > kLogOddsMax ? kLogOddsMax : (r < kLogOddsMin ? kLogOddsMin : r));
}

}  // namespace botlab
