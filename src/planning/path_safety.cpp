#include "planning/path_safety.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace botlab {

PathSafety check_path_safety(const std::vector<Pose2D>& path, const ObstacleDistanceGrid& distances,
                             double robot_radius_m, double step_cells) {
  PathSafety out;
  const GridGeometry& geo = distances.geometry();
  const double step = std::max(step_cells, 1e-3) * geo.meters_per_cell;
  auto check = [&](double x, double y, std::size_t segment) {
    ++out.samples;
    const double gx = geo.world_to_grid_x(x), gy = geo.world_to_grid_y(y);
    const bool inside = gx >= 0.0 && gy >= 0.0 && gx < geo.width && gy < geo.height;  // NaN: outside
    const CellIndex c = inside ? geo.world_to_cell(x, y) : CellIndex{-1, -1};
    char buf[200];
    if (!geo.contains(c)) {
      std::snprintf(buf, sizeof buf, "point (%.3f, %.3f) of segment %zu is outside the map", x, y, segment);
      out.problem = buf;
      out.safe = false;
      return false;
    }
    const double d = distances(c.x, c.y);
    out.min_clearance_m = std::min(out.min_clearance_m, d);
    if (!is_clear(d, robot_radius_m)) {
      std::snprintf(buf, sizeof buf,
                    "point (%.3f, %.3f) of segment %zu (cell %d, %d) is %.3f m from an obstacle, radius %.3f m", x, y,
                    segment, c.x, c.y, d, robot_radius_m);
      out.problem = buf;
      out.safe = false;
      return false;
    }
    return true;
  };
  if (path.empty()) return out;
  if (!check(path[0].x, path[0].y, 0)) return out;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Pose2D& a = path[i - 1];
    const Pose2D& b = path[i];
    const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / step)));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      if (!check(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), i - 1)) return out;
    }
  }
  return out;
}

}  // namespace botlab
