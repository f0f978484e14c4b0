#pragma once
// THE distance field: for every cell, the Euclidean distance in metres from its centre to the centre of
// the nearest occupied cell (log-odds above a threshold), by an exact distance transform (OpenCV's
// DIST_MASK_PRECISE; with `nearest` an integer one giving the same floats); with
// DistanceFieldParams::inside, inside the obstacles to the nearest free cell; with
// DistanceFieldParams::nearest, also which obstacle is the nearest to each cell. The likelihood-field
// sensor model (Probabilistic Robotics 6.4), the planner's obstacle distance grid and the scan matcher's
// surface elements all read it. Compute it only when the map changes.
#include <vector>

#include "slam/occupancy_grid.hpp"

namespace botlab {

struct DistanceFieldParams {
  int occupied_threshold = 0;     // a cell is an obstacle when its log-odds is above this
  bool unknown_is_obstacle = false;
  float max_distance_m = 1e9f;    // distances are clamped to this (a sensor model needs only ~1 m)
  // The inside half of a signed distance field: for every obstacle cell, the distance from its centre to
  // the centre of the nearest NON-obstacle cell; 0 for the other cells (the likelihood-field sensor model
  // scores beam end points behind a wall's surface by how deep they are).
  bool inside = false;
  // Also label every cell with its nearest obstacle cell (outside mode only): nearest by the distance
  // from the cell's centre to the obstacle's site, the obstacle cell's centre or, when sites are given,
  // a point of the obstacle's own (the mean of its scan points: the scan matcher's surfels).
  bool nearest = false;
};

class DistanceField {
 public:
  DistanceField() = default;
  // site_xy (with DistanceFieldParams::nearest): for every cell, the world x and y of its site (read for
  // the obstacles); without it the sites are the cell centres.
  DistanceField(const OccupancyGrid& grid, const DistanceFieldParams& params = {},
                const std::vector<float>* site_xy = nullptr);
  // The same with the sites given only for the obstacles: x and y of the i-th obstacle cell in raster
  // order (row by row) at 2 i, 2 i + 1 (no per-cell array to fill when the obstacles are few).
  static DistanceField with_obstacle_sites(const OccupancyGrid& grid, const DistanceFieldParams& params,
                                           const std::vector<float>& obstacle_site_xy);

  const GridGeometry& geometry() const { return geometry_; }
  float operator()(int x, int y) const { return dist_[geometry_.index(x, y)]; }
  float at_index(std::size_t i) const { return dist_[i]; }
  // Distance at a cell, or max_distance outside the grid.
  float value_or_max(int x, int y) const { return geometry_.contains(x, y) ? (*this)(x, y) : max_distance_; }
  const std::vector<float>& values() const { return dist_; }
  // True when the grid had no obstacle at all (every distance is then max_distance).
  bool empty_of_obstacles() const { return no_obstacles_; }
  // With DistanceFieldParams::nearest: the index of cell i's nearest obstacle cell, -1 when that one's
  // site is beyond max_distance (or there is no obstacle, or nearest was not asked for).
  int nearest_obstacle(std::size_t i) const { return nearest_.empty() ? -1 : nearest_[i]; }

 private:
  void init(const OccupancyGrid& grid, const DistanceFieldParams& params, const std::vector<float>* site_xy,
            const std::vector<float>* obstacle_site_xy);
  GridGeometry geometry_;
  std::vector<float> dist_;
  std::vector<int> nearest_;
  float max_distance_ = 1e9f;
  bool no_obstacles_ = true;
};

}  // namespace botlab
