#include "planning/obstacle_distance_grid.hpp"

namespace botlab {

namespace {

bool same_geometry(const GridGeometry& a, const GridGeometry& b) {
  return a.width == b.width && a.height == b.height && a.origin_x == b.origin_x && a.origin_y == b.origin_y &&
         a.meters_per_cell == b.meters_per_cell;
}

}  // namespace

void ObstacleDistanceGrid::set_params(const ObstacleDistanceParams& params) {
  params_changed_ = params_changed_ || params.occupied_threshold != params_.occupied_threshold ||
                    params.unknown_is_obstacle != params_.unknown_is_obstacle;
  params_ = params;
}

bool ObstacleDistanceGrid::update(const OccupancyGrid& grid) {
  const std::size_t n = grid.num_cells();
  scratch_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int8_t v = grid.at_index(i);
    scratch_[i] = (v > params_.occupied_threshold || (params_.unknown_is_obstacle && v == 0)) ? 1 : 0;
  }
  const bool unchanged = !params_changed_ && !empty() && same_geometry(grid.geometry(), field_.geometry()) &&
                         scratch_ == mask_;
  if (unchanged) return false;
  DistanceFieldParams dp;
  dp.occupied_threshold = params_.occupied_threshold;
  dp.unknown_is_obstacle = params_.unknown_is_obstacle;
  field_ = DistanceField(grid, dp);
  mask_.swap(scratch_);
  params_changed_ = false;
  ++version_;
  return true;
}

}  // namespace botlab
