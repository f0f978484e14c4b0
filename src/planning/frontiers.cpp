#include "planning/frontiers.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>

#include "common/grid_components.hpp"
#include "common/nearest_cell.hpp"

namespace botlab {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr int kDx8[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy8[8] = {0, 0, 1, -1, 1, -1, 1, -1};

using QueueItem = std::pair<float, uint32_t>;  // (cost, flat index)
using MinQueue = std::priority_queue<QueueItem, std::vector<QueueItem>, std::greater<QueueItem>>;

bool is_frontier_cell(const std::vector<CellClass>& cls, const GridGeometry& g, int x, int y, int nbrs,
                      bool outside_is_unknown) {
  if (cls[g.index(x, y)] != CellClass::kFree) return false;
  for (int k = 0; k < nbrs; ++k) {
    const int nx = x + kDx8[k], ny = y + kDy8[k];
    // Outside the grid (FrontierParams::outside_is_unknown).
    if (!g.contains(nx, ny)) {
      if (outside_is_unknown) return true;
      continue;
    }
    if (cls[g.index(nx, ny)] == CellClass::kUnknown) return true;
  }
  return false;
}

std::vector<std::size_t> frontier_cells(const std::vector<CellClass>& cls, const GridGeometry& g,
                                        const FrontierParams& p) {
  const int nbrs = p.four_neighbour_frontier ? 4 : 8;
  std::vector<std::size_t> out;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if (is_frontier_cell(cls, g, x, y, nbrs, p.outside_is_unknown)) out.push_back(g.index(x, y));
  return out;
}

// Labels the 4-connected unknown regions; returns each cell's label (-1 for known cells) and fills
// `sizes` with each label's cell count.
std::vector<int32_t> label_unknown_regions(const std::vector<CellClass>& cls, const GridGeometry& g,
                                           std::vector<int>* sizes) {
  std::vector<int32_t> label;
  label_components(
      g, Connectivity::kFour, [&](int x, int y) { return cls[g.index(x, y)] == CellClass::kUnknown; }, &label, sizes);
  return label;
}

// Total size of the distinct unknown regions 4-adjacent to (or, with 8 neighbours, around) the group.
// The outside of the grid is one unbounded unknown region (it is never a hole).
int bordering_unknown_cells(const std::vector<std::size_t>& group, const GridGeometry& g,
                            const std::vector<int32_t>& label, const std::vector<int>& sizes, bool outside_is_unknown) {
  std::vector<int32_t> seen;  // a frontier borders very few regions: a linear set is enough
  int total = 0;
  for (std::size_t i : group) {
    const CellIndex c = g.cell_of_index(i);
    for (int k = 0; k < 8; ++k) {
      const int nx = c.x + kDx8[k], ny = c.y + kDy8[k];
      if (!g.contains(nx, ny)) {
        if (outside_is_unknown) return std::numeric_limits<int>::max();
        continue;
      }
      const int32_t l = label[g.index(nx, ny)];
      if (l < 0 || std::find(seen.begin(), seen.end(), l) != seen.end()) continue;
      seen.push_back(l);
      total += sizes[l];
    }
  }
  return total;
}

bool is_safe(const std::vector<CellClass>& cls, const DistanceField& dist, std::size_t i, float safe_m) {
  return cls[i] == CellClass::kFree && dist.at_index(i) >= safe_m;
}

// The nearest safe free cell to `c` (Euclidean) within radius_cells, or false when there is none.
bool nearest_safe_cell(const std::vector<CellClass>& cls, const DistanceField& dist, const GridGeometry& g,
                       CellIndex c, int radius_cells, float safe_m, CellIndex* out) {
  return nearest_cell(
      g, c, radius_cells, [&](int x, int y) { return is_safe(cls, dist, g.index(x, y), safe_m); }, out);
}

// Searches outward from the frontier for the nearest cell the robot can reach (a cell of the reach map:
// safe from walls and from the unknown). The search starts at every frontier cell, each with its distance
// to the middle cell as initial cost (so the goal lies near the middle when it can), and spreads over free
// cells the robot's body fits in as far as walls go (wall distance >= clearance; the unknown may be near:
// frontier cells always are). So it never crosses a gap narrower than the robot to a goal on the other side.
// `stamp`/`cost` are scratch arrays shared by all frontiers (stamp marks cells touched by this search).
bool find_goal_cell(const std::vector<CellClass>& cls, const ReachMap& reach, const DistanceField& wall_dist,
                    float clearance_m, const GridGeometry& g, const Frontier& f, double max_search_m,
                    std::vector<uint32_t>* stamp, uint32_t id, std::vector<float>* cost, MinQueue* queue,
                    CellIndex* goal) {
  const float res = static_cast<float>(g.meters_per_cell);
  const float step[8] = {res, res, res, res, static_cast<float>(res * kSqrt2), static_cast<float>(res * kSqrt2),
                         static_cast<float>(res * kSqrt2), static_cast<float>(res * kSqrt2)};
  while (!queue->empty()) queue->pop();
  for (const CellIndex& c : f.cells) {
    const std::size_t i = g.index(c);
    const float c0 = static_cast<float>(std::hypot(c.x - f.middle.x, c.y - f.middle.y) * g.meters_per_cell);
    if (c0 > max_search_m) continue;
    (*stamp)[i] = id;
    (*cost)[i] = c0;
    queue->push({c0, static_cast<uint32_t>(i)});
  }
  while (!queue->empty()) {
    const auto [c, i] = queue->top();
    queue->pop();
    if (c > (*cost)[i]) continue;  // a stale entry
    if (reach.cost[i] < ReachMap::kUnreachable) {
      *goal = g.cell_of_index(i);
      return true;
    }
    const CellIndex ci = g.cell_of_index(i);
    for (int k = 0; k < 8; ++k) {
      const int nx = ci.x + kDx8[k], ny = ci.y + kDy8[k];
      if (!g.contains(nx, ny)) continue;
      const std::size_t ni = g.index(nx, ny);
      if (cls[ni] != CellClass::kFree || wall_dist.at_index(ni) < clearance_m) continue;
      const float nc = c + step[k];
      if (nc > max_search_m) continue;
      if ((*stamp)[ni] == id && (*cost)[ni] <= nc) continue;
      (*stamp)[ni] = id;
      (*cost)[ni] = nc;
      queue->push({nc, static_cast<uint32_t>(ni)});
    }
  }
  return false;
}

void describe_frontier(const std::vector<std::size_t>& group, const GridGeometry& g, Frontier* f) {
  f->cells.reserve(group.size());
  double sx = 0.0, sy = 0.0;
  for (std::size_t i : group) {
    const CellIndex c = g.cell_of_index(i);
    f->cells.push_back(c);
    sx += g.cell_center_x(c.x);
    sy += g.cell_center_y(c.y);
  }
  f->centroid_x = sx / group.size();
  f->centroid_y = sy / group.size();
  double best = std::numeric_limits<double>::infinity();
  for (const CellIndex& c : f->cells) {
    const double d = std::hypot(g.cell_center_x(c.x) - f->centroid_x, g.cell_center_y(c.y) - f->centroid_y);
    if (d < best) {
      best = d;
      f->middle = c;
    }
  }
  f->middle_x = g.cell_center_x(f->middle.x);
  f->middle_y = g.cell_center_y(f->middle.y);
  f->length_m = group.size() * g.meters_per_cell;
}

}  // namespace

std::vector<CellClass> classify_cells(const OccupancyGrid& map, const FrontierParams& p) {
  std::vector<CellClass> cls(map.num_cells());
  for (std::size_t i = 0; i < cls.size(); ++i) {
    const int v = map.at_index(i);
    cls[i] = v < p.free_below ? CellClass::kFree : (v > p.occupied_above ? CellClass::kOccupied : CellClass::kUnknown);
  }
  return cls;
}

ReachMap compute_reach_map(const std::vector<CellClass>& cls, const DistanceField& dist, const Pose2D& robot,
                           const FrontierParams& p) {
  ReachMap r;
  r.geometry = dist.geometry();
  const GridGeometry& g = r.geometry;
  r.cost.assign(g.num_cells(), ReachMap::kUnreachable);
  const float safe_m = static_cast<float>(p.safe_distance_m());
  r.robot_cell = g.world_to_cell(robot.x, robot.y);
  const int radius = static_cast<int>(std::ceil(p.max_start_search_m / g.meters_per_cell));
  if (!nearest_safe_cell(cls, dist, g, r.robot_cell, radius, safe_m, &r.start_cell)) return r;
  r.start_valid = true;
  r.start_adjusted = r.start_cell != r.robot_cell;

  const float res = static_cast<float>(g.meters_per_cell);
  const float step[8] = {res, res, res, res, static_cast<float>(res * kSqrt2), static_cast<float>(res * kSqrt2),
                         static_cast<float>(res * kSqrt2), static_cast<float>(res * kSqrt2)};
  std::vector<QueueItem> storage;
  storage.reserve(g.num_cells() / 4 + 16);
  MinQueue queue(std::greater<QueueItem>(), std::move(storage));
  const std::size_t s = g.index(r.start_cell);
  r.cost[s] = 0.0f;
  queue.push({0.0f, static_cast<uint32_t>(s)});
  while (!queue.empty()) {
    const auto [c, i] = queue.top();
    queue.pop();
    if (c > r.cost[i]) continue;
    const CellIndex ci = g.cell_of_index(i);
    for (int k = 0; k < 8; ++k) {
      const int nx = ci.x + kDx8[k], ny = ci.y + kDy8[k];
      if (!g.contains(nx, ny)) continue;
      const std::size_t ni = g.index(nx, ny);
      const float nc = c + step[k];
      if (nc >= r.cost[ni] || !is_safe(cls, dist, ni, safe_m)) continue;
      r.cost[ni] = nc;
      queue.push({nc, static_cast<uint32_t>(ni)});
    }
  }
  return r;
}

std::vector<std::size_t> find_frontier_cells(const OccupancyGrid& map, const FrontierParams& p) {
  return frontier_cells(classify_cells(map, p), map.geometry(), p);
}

std::vector<std::vector<std::size_t>> group_frontier_cells(const GridGeometry& g,
                                                           const std::vector<std::size_t>& cells) {
  std::vector<uint8_t> is_frontier(g.num_cells(), 0);
  for (std::size_t i : cells) is_frontier[i] = 1;
  std::vector<int32_t> label;
  const int n = label_components(
      g, Connectivity::kEight, [&](int x, int y) { return is_frontier[g.index(x, y)] != 0; }, &label);
  // Groups in the order of their first cell, each in increasing index order.
  std::vector<std::vector<std::size_t>> groups(n);
  for (std::size_t i = 0; i < label.size(); ++i)
    if (label[i] >= 0) groups[label[i]].push_back(i);
  return groups;
}

FrontierSet find_frontiers(const OccupancyGrid& map, const DistanceField& dist, const Pose2D& robot,
                           const FrontierParams& p) {
  FrontierSet out;
  const GridGeometry& g = map.geometry();
  if (dist.values().size() != map.num_cells() || dist.geometry().width != g.width) {
    return find_frontiers(map, robot, p);  // a distance field of another grid: compute the right one
  }
  const std::vector<CellClass> cls = classify_cells(map, p);
  out.reach = compute_reach_map(cls, dist, robot, p);

  const std::vector<std::size_t> cells = frontier_cells(cls, g, p);
  out.num_frontier_cells = static_cast<int>(cells.size());
  if (cells.empty()) return out;

  std::vector<int> region_sizes;
  std::vector<int32_t> region_label;
  if (p.min_unknown_region_cells > 0) region_label = label_unknown_regions(cls, g, &region_sizes);

  // Walls only (the unknown is no obstacle here): where the robot's body fits, for the goal search.
  DistanceFieldParams wall_params;
  wall_params.occupied_threshold = p.occupied_above;
  wall_params.unknown_is_obstacle = false;
  const DistanceField wall_dist(map, wall_params);
  const float clearance = static_cast<float>(p.goal_search_clearance_m);
  std::vector<uint32_t> stamp(g.num_cells(), 0);
  std::vector<float> scratch(g.num_cells(), 0.0f);
  MinQueue queue;
  uint32_t search_id = 0;
  for (const auto& group : group_frontier_cells(g, cells)) {
    if (static_cast<int>(group.size()) < p.min_frontier_cells) {
      ++out.dropped_small;
      continue;
    }
    Frontier f;
    if (p.min_unknown_region_cells > 0) {
      f.unknown_cells = bordering_unknown_cells(group, g, region_label, region_sizes, p.outside_is_unknown);
      if (f.unknown_cells < p.min_unknown_region_cells) {
        ++out.dropped_holes;
        continue;
      }
    }
    describe_frontier(group, g, &f);
    if (out.reach.start_valid &&
        find_goal_cell(cls, out.reach, wall_dist, clearance, g, f, p.max_goal_search_m, &stamp, ++search_id,
                       &scratch, &queue, &f.goal_cell)) {
      f.has_goal = true;
      f.goal_x = g.cell_center_x(f.goal_cell.x);
      f.goal_y = g.cell_center_y(f.goal_cell.y);
      f.path_cost_m = out.reach.at(f.goal_cell);
    } else {
      ++out.without_goal;
    }
    out.frontiers.push_back(std::move(f));
  }
  return out;
}

FrontierSet find_frontiers(const OccupancyGrid& map, const Pose2D& robot, const FrontierParams& p) {
  DistanceFieldParams dp;
  dp.occupied_threshold = p.occupied_above;
  dp.unknown_is_obstacle = p.unknown_is_obstacle;
  return find_frontiers(map, DistanceField(map, dp), robot, p);
}

}  // namespace botlab
