#pragma once
// The simulated world: a grid of wall cells, which is also the ground-truth map.
//
// A world comes from a botlab .map file (its occupied cells, log-odds > 0, are walls) or from a world
// file (world_file.hpp: walls as thick segments, boxes, polygons) rasterised at 5 cm. Either way the
// simulator sees only the raster: the lidar casts against wall cells and the robot disc collides with
// wall cells. Casting against the raster rather than the exact segments keeps one code path for both
// kinds of world and makes the ground-truth map exactly what the sensor sees (so a perfect SLAM would
// score a map correlation of 1 against it); the cost is 5 cm staircases on diagonal walls, below the
// lidar's noise at typical ranges.
#include <cstdint>
#include <string>
#include <vector>

#include "common/grid_geometry.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab {

class World {
 public:
  World() = default;
  // walls: one flag per cell of `geometry` (row-major, GridGeometry::index), non-zero = wall.
  World(const GridGeometry& geometry, std::vector<uint8_t> walls);
  // Walls are the cells of `grid` with log-odds > 0.
  static World from_grid(const OccupancyGrid& grid);

  const GridGeometry& geometry() const { return geometry_; }
  bool is_wall(int x, int y) const { return geometry_.contains(x, y) && walls_[geometry_.index(x, y)] != 0; }
  std::size_t wall_count() const;

  // The ground-truth map: walls +127, every other cell -127 (free).
  OccupancyGrid ground_truth() const;

  // The exact grid traversal (common/grid_traversal.hpp, one side at a lattice corner) from (x, y) along
  // the unit direction (dx, dy).
  // Returns the distance to the boundary of the first wall cell, 0 when (x, y) is inside a wall, or
  // a negative value when no wall lies within max_range (or the ray leaves the grid first).
  double cast_ray(double x, double y, double dx, double dy, double max_range) const;

  // True when a disc of `radius` centred at (x, y) overlaps the interior of a wall cell (or leaves
  // the grid: outside the grid counts as wall, so the robot cannot drive off the world).
  bool disc_collides(double x, double y, double radius) const;

 private:
  GridGeometry geometry_;
  std::vector<uint8_t> walls_;
};

// Loads a world: a ".map" file (occupied cells are walls) or a world file (any other name; see
// world_file.hpp). Throws std::runtime_error (MapFileError / WorldFileError) naming file and line.
World load_world(const std::string& path);

}  // namespace botlab
