#pragma once
// Frontiers of an occupancy grid (Yamauchi 1997, "A frontier-based approach for autonomous exploration";
// the same definitions as explore_lite's frontier_search): a frontier cell is a known-free cell next to
// an unknown cell (by default cells outside the grid are unknown: outside_is_unknown); frontier cells
// are grouped into connected frontiers; each frontier gets a safe goal cell near it that the robot can
// reach, and the cost of the path to it. A pure function of the map,
// the obstacle distances and the robot's pose.
#include <cstdint>
#include <limits>
#include <vector>

#include "common/grid_geometry.hpp"
#include "common/pose.hpp"
#include "planning/robot_radius.hpp"
#include "slam/distance_field.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab {

struct FrontierParams {
  // Cell classes from log-odds: free when below free_below, occupied when above occupied_above,
  // unknown otherwise (the defaults give the project's convention: < 0 free, > 0 occupied, 0 unknown).
  int free_below = 0;
  int occupied_above = 0;
  // A free cell is a frontier cell when one of its 4 (or, with false, 8) neighbours is unknown.
  bool four_neighbour_frontier = true;
  // Cells outside the grid count as unknown (an unbounded unknown region): a growing map extends there,
  // and free space reaching a fixed map's edge means the world goes on past it, so exploration must not
  // call such a map complete. False: the grid's edge closes the world (the definitions on small grids).
  bool outside_is_unknown = true;
  // Frontier groups with fewer cells are dropped (5 cells = 0.25 m at 5 cm: narrower than the robot).
  int min_frontier_cells = 5;
  // Groups that border only unknown areas smaller than this many cells (holes the scans missed inside
  // mapped space, not unexplored space) are dropped; 0 keeps them.
  int min_unknown_region_cells = 12;
  // Safety: a cell is safe for the robot when its obstacle distance (centre to the nearest obstacle
  // cell centre) is at least robot_radius_m + safety_margin_m.
  double robot_radius_m = kRobotRadiusM;  // the planner's (robot_radius.hpp)
  double safety_margin_m = 0.05;
  // The goal search spreads from the frontier over free cells at least goal_search_clearance_m from walls
  // (the robot's body fits; the unknown may be near) to the nearest reachable safe cell, at most
  // max_goal_search_m (path length) from the frontier's middle cell. A frontier behind a gap narrower
  // than the robot thus gets no goal on the near side of the gap.
  double goal_search_clearance_m = 0.10;
  double max_goal_search_m = 1.5;
  // When the robot's cell is not safe (drift put it in an obstacle's margin), the search for paths
  // starts at the nearest safe free cell within this distance.
  double max_start_search_m = 0.5;
  // Only for the overload that computes its own distance field: unknown cells count as obstacles, as
  // they do for the planner (botlab), so a goal is clear of the unknown as well as of the walls.
  bool unknown_is_obstacle = true;

  double safe_distance_m() const { return robot_radius_m + safety_margin_m; }
};

// Cell classes, one byte per cell.
enum class CellClass : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };
std::vector<CellClass> classify_cells(const OccupancyGrid& map, const FrontierParams& params);

// Path costs from the robot over safe free cells (8-connected, metres), by Dijkstra: one pass gives the
// cost to every frontier goal at once.
struct ReachMap {
  static constexpr float kUnreachable = std::numeric_limits<float>::infinity();
  GridGeometry geometry;
  std::vector<float> cost;     // metres from the start cell, kUnreachable where not reachable
  bool start_valid = false;    // a safe start cell was found
  CellIndex robot_cell;        // the robot's own cell
  CellIndex start_cell;        // where the search started (the nearest safe cell to the robot)
  bool start_adjusted = false; // start_cell != robot_cell because the robot's cell was not safe
  float at(CellIndex c) const { return geometry.contains(c) ? cost[geometry.index(c)] : kUnreachable; }
  bool reachable(CellIndex c) const { return at(c) < kUnreachable; }
};

ReachMap compute_reach_map(const std::vector<CellClass>& classes, const DistanceField& dist,
                           const Pose2D& robot, const FrontierParams& params);

struct Frontier {
  std::vector<CellIndex> cells;     // the frontier cells, in raster order (row 0 first)
  double centroid_x = 0.0, centroid_y = 0.0;  // world metres
  CellIndex middle;                 // the frontier cell nearest the centroid: the frontier's position
  double middle_x = 0.0, middle_y = 0.0;      // its centre, world metres
  double length_m = 0.0;            // cells * meters_per_cell: the expected gain
  int unknown_cells = 0;            // size of the unknown area(s) it borders (INT_MAX: the outside)
  bool has_goal = false;            // a safe, reachable goal cell was found near it
  CellIndex goal_cell;
  double goal_x = 0.0, goal_y = 0.0;  // the goal cell's centre
  double path_cost_m = std::numeric_limits<double>::infinity();  // robot -> goal over safe cells
};

struct FrontierSet {
  std::vector<Frontier> frontiers;  // every frontier kept (with or without a goal), in raster order
  int num_frontier_cells = 0;       // all frontier cells, before grouping and dropping
  int dropped_small = 0;            // groups dropped: fewer than min_frontier_cells
  int dropped_holes = 0;            // groups dropped: they border only a small enclosed unknown hole
  int without_goal = 0;             // frontiers kept but with no safe reachable goal cell near them
  ReachMap reach;
};

// The frontiers of `map`. `dist` is the obstacle distance field of the same grid (the planner's, so that
// goals the frontier search calls safe are safe for the planner too).
FrontierSet find_frontiers(const OccupancyGrid& map, const DistanceField& dist, const Pose2D& robot,
                           const FrontierParams& params = {});
// Same, computing the distance field (obstacles: occupied cells, and unknown ones when unknown_is_obstacle).
FrontierSet find_frontiers(const OccupancyGrid& map, const Pose2D& robot, const FrontierParams& params = {});

// Only the detection and grouping steps (for tests and tools): frontier cells as flat indices in
// raster order, and their 8-connected groups, before any dropping.
std::vector<std::size_t> find_frontier_cells(const OccupancyGrid& map, const FrontierParams& params = {});
std::vector<std::vector<std::size_t>> group_frontier_cells(const GridGeometry& geometry,
                                                           const std::vector<std::size_t>& cells);

}  // namespace botlab
