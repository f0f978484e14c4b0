#pragma once
// Waypoint pruning: turns the A* cell path into the few waypoints a controller drives between.
//
// A straight segment is "clear" when every cell it passes through (an exact cell traversal, after
// Amanatides and Woo 1987; at an exact lattice corner both side cells count) is farther than the
// clearance from the nearest obstacle (obstacle_distance_grid.hpp, is_clear) -- the same test A* applies
// to the cells it enters, so the raw A* path is always clear and pruning keeps it so.
// Pruning (1) drops points lying on the segment between their neighbours, (2) walks forward from each
// kept waypoint to the farthest point still reachable by one clear segment (string pulling), then
// (3) removes any remaining waypoint whose two neighbours see each other, until none can go.
#include <cstddef>
#include <optional>
#include <vector>

#include "common/pose.hpp"
#include "planning/astar.hpp"
#include "planning/obstacle_distance_grid.hpp"

namespace botlab {

struct PruneParams {
  double clearance_m = 0.1;  // segments keep more than this from obstacle cell centres (the robot radius)
};

// Calls visit(x, y) for every cell the segment a-b passes through, in order, until visit returns false.
// Returns false when stopped. Cells may lie outside the grid (visit must check); the points must be
// finite and within a few billion cells of the grid.
template <class Visit>
bool for_each_cell_on_segment(const GridGeometry& geo, double ax, double ay, double bx, double by, Visit&& visit);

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

// ---- implementation of the template ----
template <class Visit>
bool for_each_cell_on_segment(const GridGeometry& geo, double ax, double ay, double bx, double by, Visit&& visit) {
  const double x0 = geo.world_to_grid_x(ax), y0 = geo.world_to_grid_y(ay);
  const double x1 = geo.world_to_grid_x(bx), y1 = geo.world_to_grid_y(by);
  int cx = static_cast<int>(std::floor(x0)), cy = static_cast<int>(std::floor(y0));
  const int ex = static_cast<int>(std::floor(x1)), ey = static_cast<int>(std::floor(y1));
  if (!visit(cx, cy)) return false;
  const double dx = x1 - x0, dy = y1 - y0;
  const int sx = ex > cx ? 1 : (ex < cx ? -1 : 0), sy = ey > cy ? 1 : (ey < cy ? -1 : 0);
  // Parameter t in [0, 1] along the segment at which the next vertical / horizontal cell border is crossed.
  const double inf = 1e300;
  const double tdx = sx != 0 ? 1.0 / std::fabs(dx) : inf, tdy = sy != 0 ? 1.0 / std::fabs(dy) : inf;
  double tx = sx > 0 ? (cx + 1 - x0) * tdx : (sx < 0 ? (x0 - cx) * tdx : inf);
  double ty = sy > 0 ? (cy + 1 - y0) * tdy : (sy < 0 ? (y0 - cy) * tdy : inf);
  int left_x = std::abs(ex - cx), left_y = std::abs(ey - cy);  // steps still to take: the loop always ends
  constexpr double kCornerEps = 1e-9;
  while (left_x > 0 || left_y > 0) {
    if (left_x > 0 && left_y > 0 && std::fabs(tx - ty) < kCornerEps) {
      // Through a lattice corner: both cells beside it count as touched.
      if (!visit(cx + sx, cy) || !visit(cx, cy + sy)) return false;
      cx += sx, cy += sy, tx += tdx, ty += tdy, --left_x, --left_y;
    } else if (left_y == 0 || (left_x > 0 && tx < ty)) {
      cx += sx, tx += tdx, --left_x;
    } else {
      cy += sy, ty += tdy, --left_y;
    }
    if (!visit(cx, cy)) return false;
  }
  return true;
}

}  // namespace botlab
