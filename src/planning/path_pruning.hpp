#pragma once
// Waypoint pruning: turns the A* cell path into the few waypoints a controller drives between.
//
// A straight segment is "clear" when every cell it passes through (common/grid_traversal.hpp's exact
// traversal, for_each_cell_on_segment; at an exact lattice corner both side cells count) is farther than the
// clearance from the nearest obstacle (obstacle_distance_grid.hpp, is_clear) -- the same test A* applies
// to the cells it enters, so the raw A* path is always clear and pruning keeps it so.
// Pruning (1) drops points lying on the segment between their neighbours, (2) walks forward from each
// kept waypoint to the farthest point still reachable by one clear segment (string pulling), then
// (3) removes any remaining waypoint whose two neighbours see each other, until none can go.
#include <cstddef>
#include <optional>
#include <vector>

#include "common/grid_traversal.hpp"  // for_each_cell_on_segment
#include "common/pose.hpp"
#include "planning/astar.hpp"
#include "planning/obstacle_distance_grid.hpp"

namespace botlab {

struct PruneParams {
  double clearance_m = 0.1;  // segments keep more than this from obstacle cell centres (the robot radius)
};

// True when the segment a-b lies inside the map and clear of obstacles by more than clearance_m.
bool segment_is_clear(const ObstacleDistanceGrid& distances, double ax, double ay, double bx, double by,
                      double clearance_m);

// Removes every waypoint that is not needed (see above). Points before index `first_prunable` (with the
// segment leaving the last of them) are kept unchecked: a recovered start's first leg is not clear by
// definition. Thetas are left as given.
std::vector<Pose2D> prune_waypoints(const std::vector<Pose2D>& points, const ObstacleDistanceGrid& distances,
                                    const PruneParams& params, std::size_t first_prunable = 0);

// Each pose's theta points to the next pose; the last keeps goal_theta when given, else the heading of
// the last segment.
void assign_headings(std::vector<Pose2D>* path, std::optional<double> goal_theta);

// The pruned path for an A* result: start, the cell centres, goal; pruned; headed. A result without a
// path gives the start alone (length 1 = no path, botlab's convention).
std::vector<Pose2D> make_path(const PlanResult& result, const ObstacleDistanceGrid& distances, const Pose2D& start,
                              const Pose2D& goal, std::optional<double> goal_theta, const PruneParams& params);

// Length in metres of the polyline through the poses.
double path_length(const std::vector<Pose2D>& path);

}  // namespace botlab
