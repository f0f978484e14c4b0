#include "planning/path_pruning.hpp"

#include <cmath>

namespace botlab {

namespace {

bool same_point(const Pose2D& a, const Pose2D& b) { return std::fabs(a.x - b.x) < 1e-9 && std::fabs(a.y - b.y) < 1e-9; }

// b lies on the segment a-c, between them (the segment a-c then passes the same cells as a-b-c).
bool between(const Pose2D& a, const Pose2D& b, const Pose2D& c) {
  const double abx = b.x - a.x, aby = b.y - a.y, bcx = c.x - b.x, bcy = c.y - b.y;
  const double cross = abx * bcy - aby * bcx;
  const double scale = std::hypot(abx, aby) * std::hypot(bcx, bcy);
  return std::fabs(cross) <= 1e-12 * scale && abx * bcx + aby * bcy > 0.0;
}

}  // namespace

bool segment_is_clear(const ObstacleDistanceGrid& distances, double ax, double ay, double bx, double by,
                      double clearance_m) {
  const GridGeometry& geo = distances.geometry();
  // Both ends inside the map (checked before any conversion to int) put the whole segment inside.
  auto inside = [&geo](double x, double y) {
    const double gx = geo.world_to_grid_x(x), gy = geo.world_to_grid_y(y);
    return gx >= 0.0 && gy >= 0.0 && gx < geo.width && gy < geo.height;
  };
  if (!inside(ax, ay) || !inside(bx, by)) return false;
  return for_each_cell_on_segment(geo, ax, ay, bx, by, [&](int x, int y) {
    return geo.contains(x, y) && is_clear(distances(x, y), clearance_m);
  });
}

std::vector<Pose2D> prune_waypoints(const std::vector<Pose2D>& points, const ObstacleDistanceGrid& distances,
                                    const PruneParams& params, std::size_t first_prunable) {
  // (1) Drop repeated points and points on the straight line between their neighbours.
  std::vector<Pose2D> pts;
  pts.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!pts.empty() && same_point(pts.back(), points[i])) continue;
    if (pts.size() >= 2 && pts.size() > first_prunable &&  // never drop a kept (unprunable) point
        between(pts[pts.size() - 2], pts.back(), points[i])) {
      pts.back() = points[i];
      continue;
    }
    pts.push_back(points[i]);
  }
  const std::size_t n = pts.size();
  const std::size_t anchor0 = first_prunable == 0 ? 0 : std::min(first_prunable, n) - 1;
  if (n <= anchor0 + 2) return pts;
  auto clear = [&](const Pose2D& a, const Pose2D& b) {
    return segment_is_clear(distances, a.x, a.y, b.x, b.y, params.clearance_m);
  };
  // (2) String pulling: from each kept point, go as far as one clear segment reaches.
  std::vector<Pose2D> out(pts.begin(), pts.begin() + anchor0 + 1);
  std::size_t i = anchor0;
  while (i + 1 < n) {
    std::size_t j = i + 1;
    while (j + 1 < n && clear(pts[i], pts[j + 1])) ++j;
    out.push_back(pts[j]);
    i = j;
  }
  // (3) Drop any waypoint whose neighbours see each other, until no waypoint can go.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = anchor0 + 1; k + 1 < out.size();) {
      if (clear(out[k - 1], out[k + 1])) {
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(k));
        changed = true;
      } else {
        ++k;
      }
    }
  }
  return out;
}

void assign_headings(std::vector<Pose2D>* path, std::optional<double> goal_theta) {
  std::vector<Pose2D>& p = *path;
  if (p.empty()) return;
  double heading = p.front().theta;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double dx = p[i + 1].x - p[i].x, dy = p[i + 1].y - p[i].y;
    if (dx != 0.0 || dy != 0.0) heading = std::atan2(dy, dx);
    p[i].theta = heading;
  }
  p.back().theta = goal_theta ? wrap_angle(*goal_theta) : heading;
}

std::vector<Pose2D> make_path(const PlanResult& result, const ObstacleDistanceGrid& distances, const Pose2D& start,
                              const Pose2D& goal, std::optional<double> goal_theta, const PruneParams& params) {
  if (!result.found()) return {start};
  const GridGeometry& geo = distances.geometry();
  std::vector<Pose2D> raw;
  raw.reserve(result.cells.size() + 2);
  raw.push_back(start);
  for (const CellIndex& c : result.cells) raw.push_back({geo.cell_center_x(c.x), geo.cell_center_y(c.y), 0.0});
  raw.push_back(goal);
  // A recovered start: the leg from the given start to the first safe cell centre is kept unchecked.
  std::vector<Pose2D> path = prune_waypoints(raw, distances, params, result.start_recovered ? 2 : 0);
  if (path.size() == 1) path.push_back(goal);  // start == goal: still a path of two poses
  assign_headings(&path, goal_theta);
  return path;
}

double path_length(const std::vector<Pose2D>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += distance(path[i - 1], path[i]);
  return len;
}

}  // namespace botlab
