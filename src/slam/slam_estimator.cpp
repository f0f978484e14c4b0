#include "slam/slam_estimator.hpp"

#include <cmath>

namespace botlab {

MappingParams mapping_params_for(const SlamParams& p) {
  MappingParams m = p.mapping;
  const bool grows = p.map_grows && p.mode != SlamMode::kLocalizationOnly;
  m.grow_block_m = grows ? p.map_block_m : 0.0;
  m.max_grid_cells = p.map_max_cells;
  return m;
}

OccupancyGrid start_map_around(const Pose2D& pose, const SlamParams& p) {
  GridGeometry g;
  g.meters_per_cell = p.map_geometry.meters_per_cell;
  OccupancyGrid m(g);
  const int block = std::max(1, static_cast<int>(std::lround(p.map_block_m / g.meters_per_cell)));
  const double h = 0.5 * p.map_block_m;
  if (!m.grow_to_include(pose.x - h, pose.y - h, pose.x + h, pose.y + h, block, p.map_max_cells))
    m.grow_to_include(-h, -h, h, h, block, p.map_max_cells);  // a pose too far out: start at the origin
  return m;
}

OccupancyGrid initial_map(const SlamParams& p) {
  return p.map_grows ? start_map_around(p.initial_pose, p) : OccupancyGrid(p.map_geometry);
}

}  // namespace botlab
