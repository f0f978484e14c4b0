#pragma once
// The planner's obstacle distance grid: for every cell, the distance in metres from its centre to the
// centre of the nearest obstacle cell. It wraps THE distance field (slam/distance_field.hpp, an exact
// Euclidean distance transform) and recomputes it only when the obstacle layout of the map changes:
// update() classifies every cell (obstacle or not, one cheap pass) and compares that mask with the one
// of the last computation; log-odds changes that flip no cell's class cost no transform.
#include <cstdint>
#include <vector>

#include "slam/distance_field.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab {

// A distance d is "clear" of an obstacle for a robot of radius r when d > r + kClearanceTolerance.
// Obstacles are points at cell centres (botlab's model), so a tie (an obstacle exactly r away) is a
// collision; the tolerance keeps float rounding of such a tie (2 * 0.05f vs 0.1) on the collision side.
constexpr double kClearanceTolerance = 1e-5;
inline bool is_clear(double distance_m, double radius_m) { return distance_m > radius_m + kClearanceTolerance; }

struct ObstacleDistanceParams {
  int occupied_threshold = 0;       // a cell is an obstacle when its log-odds is above this (botlab: > 0)
  bool unknown_is_obstacle = true;  // botlab: unknown cells (log-odds 0) count as obstacles
};

class ObstacleDistanceGrid {
 public:
  ObstacleDistanceGrid() = default;
  explicit ObstacleDistanceGrid(const ObstacleDistanceParams& params) : params_(params) {}

  // Brings the distances up to date with `grid`. Returns true when they were recomputed (first map,
  // new geometry, changed parameters or a cell changed class), false when the old ones still hold.
  bool update(const OccupancyGrid& grid);
  void set_params(const ObstacleDistanceParams& params);
  const ObstacleDistanceParams& params() const { return params_; }

  bool empty() const { return field_.values().empty(); }
  const GridGeometry& geometry() const { return field_.geometry(); }
  float operator()(int x, int y) const { return field_(x, y); }
  float at_index(std::size_t i) const { return field_.at_index(i); }
  const DistanceField& field() const { return field_; }
  // Cell classes of the last computation: 1 = obstacle (occupied, or unknown when unknown_is_obstacle).
  const std::vector<uint8_t>& obstacle_mask() const { return mask_; }
  // Increases by one at every recomputation, so users can cache what they derive from the distances.
  uint64_t version() const { return version_; }

 private:
  ObstacleDistanceParams params_;
  DistanceField field_;
  std::vector<uint8_t> mask_;
  std::vector<uint8_t> scratch_;
  uint64_t version_ = 0;
  bool params_changed_ = true;
};

}  // namespace botlab
