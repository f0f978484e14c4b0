#pragma once
// Test helpers for frontiers and exploration: grids drawn as text, a ray-casting "perfect mapper" over a
// ground-truth grid, and a planner double (steepest descent on the frontier search's reach map).
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "planning/exploration.hpp"
#include "planning/frontiers.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab::test {

constexpr int8_t kFreeLogOdds = -100;
constexpr int8_t kWallLogOdds = 100;

// Rows as text, the FIRST string being row y = 0 (lowest y): '#' occupied, '.' free, anything else unknown.
inline OccupancyGrid grid_from_rows(const std::vector<std::string>& rows, double res = 0.05, double ox = 0.0,
                                    double oy = 0.0) {
  GridGeometry g;
  g.origin_x = ox;
  g.origin_y = oy;
  g.meters_per_cell = res;
  g.height = static_cast<int>(rows.size());
  g.width = static_cast<int>(rows.front().size());
  OccupancyGrid grid(g);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const char c = rows[y][x];
      grid(x, y) = c == '#' ? kWallLogOdds : c == '.' ? kFreeLogOdds : 0;
    }
  return grid;
}

// A ground-truth world: a grid of walls ('#' cells) and free space; everything else free.
// reveal() marks what a 360-degree lidar at `p` sees in `map` (same geometry), like a perfect SLAM.
struct TruthWorld {
  OccupancyGrid truth;   // > 0: wall
  double max_range_m = 2.0;
  int beams = 720;

  bool wall(int x, int y) const { return !truth.contains(x, y) || truth(x, y) > 0; }
  void reveal(const Pose2D& p, OccupancyGrid* map) const {
    const GridGeometry& g = truth.geometry();
    const double step = 0.25 * g.meters_per_cell;
    for (int b = 0; b < beams; ++b) {
      const double a = 2.0 * kPi * b / beams;
      const double dx = std::cos(a), dy = std::sin(a);
      for (double r = 0.0; r <= max_range_m; r += step) {
        const CellIndex c = g.world_to_cell(p.x + r * dx, p.y + r * dy);
        if (!g.contains(c)) break;
        if (wall(c.x, c.y)) {
          (*map)(c.x, c.y) = kWallLogOdds;
          break;
        }
        (*map)(c.x, c.y) = kFreeLogOdds;
      }
    }
  }
};

// A world on a 5 cm grid with its origin at (ox, oy); `wall(x, y)` in world metres says where walls are.
inline TruthWorld make_world(double w_m, double h_m, double ox, double oy,
                             const std::function<bool(double, double)>& wall) {
  GridGeometry g;
  g.origin_x = ox;
  g.origin_y = oy;
  g.meters_per_cell = 0.05;
  g.width = static_cast<int>(std::lround(w_m / 0.05));
  g.height = static_cast<int>(std::lround(h_m / 0.05));
  TruthWorld t;
  t.truth = OccupancyGrid(g);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      t.truth(x, y) = wall(g.cell_center_x(x), g.cell_center_y(y)) ? kWallLogOdds : kFreeLogOdds;
  return t;
}

// A planner double: Dijkstra over safe cells from the start (the frontier search's reach map), then
// steepest descent from the goal back to the start. Fails when the goal is not reachable.
inline PathQueryResult grid_planner(const Pose2D& start, const Pose2D& goal, const OccupancyGrid& map,
                                    const FrontierParams& fp = {}) {
  PathQueryResult out;
  DistanceFieldParams dp;
  dp.unknown_is_obstacle = true;
  const DistanceField dist(map, dp);
  FrontierParams p = fp;
  p.safety_margin_m = 0.0;  // the planner only needs the radius; frontier goals keep the margin too
  const ReachMap reach = compute_reach_map(classify_cells(map, p), dist, start, p);
  const GridGeometry& g = map.geometry();
  CellIndex c = g.world_to_cell(goal.x, goal.y);
  if (!reach.start_valid) {
    out.reason = "start not safe";
    return out;
  }
  if (!reach.reachable(c)) {
    out.reason = "goal not reachable";
    return out;
  }
  std::vector<Pose2D> rev{goal};
  while (c != reach.start_cell) {
    CellIndex best = c;
    float best_cost = reach.at(c);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex n{c.x + dx, c.y + dy};
        if (reach.at(n) < best_cost) {
          best_cost = reach.at(n);
          best = n;
        }
      }
    if (best == c) break;
    c = best;
    rev.push_back({g.cell_center_x(c.x), g.cell_center_y(c.y), 0.0});
  }
  rev.push_back(start);
  out.found = true;
  out.path.assign(rev.rbegin(), rev.rend());
  return out;
}

// A perfect path follower: moves along the path it was given by step_m per call, vertex after vertex.
struct Follower {
  std::vector<Pose2D> path;
  std::size_t next = 0;
  void set_path(const std::vector<Pose2D>& p) {
    path = p;
    next = 0;
  }
  Pose2D step(const Pose2D& pose, double step_m) {
    Pose2D p = pose;
    double left = step_m;
    while (left > 1e-12 && next < path.size()) {
      const double d = distance(p, path[next]);
      if (d < 1e-9) {
        ++next;
        continue;
      }
      const double t = std::min(1.0, left / d);
      p.theta = std::atan2(path[next].y - p.y, path[next].x - p.x);
      p.x += t * (path[next].x - p.x);
      p.y += t * (path[next].y - p.y);
      left -= t * d;
    }
    return p;
  }
};

}  // namespace botlab::test
