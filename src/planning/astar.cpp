#include "planning/astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/grid_components.hpp"
#include "common/nearest_cell.hpp"

namespace botlab {

namespace {

// Heap order: the entry with the smallest f comes first; among equal f, the one with the larger g
// (nearer the goal), which keeps A* from widening over plateaus of equal f.
template <class E>
inline bool before(const E& a, const E& b) {
  return a.f < b.f || (a.f == b.f && a.g > b.g);
}

std::string format_point(double x, double y) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f)", x, y);
  return buf;
}

std::string format_cell(CellIndex c) {
  return "cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

}  // namespace

ParamSchema astar_param_schema(AStarParams* p) {
  ParamSchema s;
  s.add("robot_radius_m", &p->robot_radius_m, "cells at most this far from an obstacle are never entered, m",
        non_negative())
      .add("obstacle_cost_distance_m", &p->obstacle_cost_distance_m, "obstacles nearer than this cost extra, m",
           non_negative())
      .add("obstacle_cost_weight", &p->obstacle_cost_weight,
           "extra cost at the robot radius, as a share of the step length (0: off)", non_negative())
      .add("obstacle_cost_exponent", &p->obstacle_cost_exponent, "shape of the extra cost", positive())
      .add("unknown_is_blocked", &p->unknown_is_blocked, "unknown cells are obstacles")
      .add("occupied_threshold", &p->occupied_threshold, "a cell is occupied above this log-odds", between(-128, 127))
      .add("recover_start", &p->recover_start, "plan from the nearest safe cell when the start is in a margin")
      .add("start_recovery_radius_m", &p->start_recovery_radius_m, "how far to look for that safe cell, m",
           non_negative());
  return s;
}

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kFound: return "found";
    case PlanStatus::kNoMap: return "no_map";
    case PlanStatus::kStartOutsideMap: return "start_outside_map";
    case PlanStatus::kGoalOutsideMap: return "goal_outside_map";
    case PlanStatus::kStartInObstacle: return "start_in_obstacle";
    case PlanStatus::kGoalInObstacle: return "goal_in_obstacle";
    case PlanStatus::kStartInUnknown: return "start_in_unknown";
    case PlanStatus::kGoalInUnknown: return "goal_in_unknown";
    case PlanStatus::kStartTooCloseToObstacle: return "start_too_close_to_obstacle";
    case PlanStatus::kGoalTooCloseToObstacle: return "goal_too_close_to_obstacle";
    case PlanStatus::kNoPath: return "no_path";
  }
  return "unknown_status";
}

AStarPlanner::AStarPlanner(const AStarParams& params) { set_params(params); }

void AStarPlanner::set_params(const AStarParams& params) {
  params_ = params;
  ObstacleDistanceParams dp;
  dp.occupied_threshold = params.occupied_threshold;
  dp.unknown_is_obstacle = params.unknown_is_blocked;
  distances_.set_params(dp);
  table_valid_ = false;
  if (has_map()) set_map(grid_);  // the classes, distances and costs depend on the parameters
}

bool AStarPlanner::set_map(const OccupancyGrid& grid) {
  if (&grid != &grid_) grid_ = grid;
  const bool recomputed = distances_.update(grid);
  const std::size_t n = grid.num_cells();
  cell_kind_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int8_t v = grid.at_index(i);
    cell_kind_[i] = v > params_.occupied_threshold ? kOccupied : (v == 0 ? kUnknown : kFree);
  }
  if (recomputed || !table_valid_ || table_version_ != distances_.version()) rebuild_cost_table();
  return recomputed;
}

void AStarPlanner::rebuild_cost_table() {
  const GridGeometry& geo = distances_.geometry();
  const std::size_t n = geo.num_cells();
  const double r = params_.robot_radius_m;
  const double d_max = params_.obstacle_cost_distance_m;
  const bool penalty_on = params_.obstacle_cost_weight > 0.0 && d_max > r;
  step_factor_.assign(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const bool blocked = cell_kind_[i] == kOccupied || (cell_kind_[i] == kUnknown && params_.unknown_is_blocked);
    const double d = distances_.at_index(i);
    if (blocked || !is_clear(d, r)) continue;
    double factor = 1.0;
    if (penalty_on && d < d_max) {
      const double u = (d_max - d) / (d_max - r), e = params_.obstacle_cost_exponent;
      factor += params_.obstacle_cost_weight * (e == 2.0 ? u * u : (e == 1.0 ? u : std::pow(u, e)));
    }
    step_factor_[i] = static_cast<float>(factor);
  }
  const double res = geo.meters_per_cell;
  for (int k = 0; k < 8; ++k) {
    offset_[k] = dy_[k] * geo.width + dx_[k];
    step_m_[k] = (dx_[k] != 0 && dy_[k] != 0) ? res * std::sqrt(2.0) : res;
  }
  nodes_.assign(n, Node{0.0, -1, kClosed, 0u});
  heap_.reserve(std::min<std::size_t>(n, std::size_t{1} << 16));  // grows (rarely) beyond, and keeps it
  stamp_ = 0;
  table_version_ = distances_.version();
  table_valid_ = true;
  label_components();
}

// Regions of traversable cells. A diagonal move needs both orthogonal neighbours traversable, so it
// never joins cells that are not already 4-connected: the regions are the 4-connected components.
void AStarPlanner::label_components() {
  const GridGeometry& geo = distances_.geometry();
  botlab::label_components(geo, Connectivity::kFour,
                           [this, w = geo.width](int x, int y) { return step_factor_[y * w + x] > 0.0f; }, &component_);
}

void AStarPlanner::heap_sift_up(std::size_t i) {
  const HeapEntry e = heap_[i];
  while (i > 0) {
    const std::size_t p = (i - 1) / 2;
    if (!before(e, heap_[p])) break;
    heap_[i] = heap_[p];
    nodes_[heap_[i].index].heap_pos = static_cast<int32_t>(i);
    i = p;
  }
  heap_[i] = e;
  nodes_[e.index].heap_pos = static_cast<int32_t>(i);
}

void AStarPlanner::heap_pop() {
  const HeapEntry last = heap_.back();
  heap_.pop_back();
  const std::size_t n = heap_.size();
  if (n == 0) return;
  std::size_t i = 0;
  for (;;) {
    std::size_t c = 2 * i + 1;
    if (c >= n) break;
    if (c + 1 < n && before(heap_[c + 1], heap_[c])) ++c;
    if (!before(heap_[c], last)) break;
    heap_[i] = heap_[c];
    nodes_[heap_[i].index].heap_pos = static_cast<int32_t>(i);
    i = c;
  }
  heap_[i] = last;
  nodes_[last.index].heap_pos = static_cast<int32_t>(i);
}

double AStarPlanner::heuristic(int x, int y, int gx, int gy) const {
  const int ax = std::abs(gx - x), ay = std::abs(gy - y);
  const int lo = std::min(ax, ay), hi = std::max(ax, ay);
  return (hi - lo) * step_m_[0] + lo * step_m_[4];  // octile distance
}

PlanStatus AStarPlanner::check_endpoint(double wx, double wy, bool is_start, CellIndex* cell,
                                        std::string* why) const {
  const GridGeometry& geo = distances_.geometry();
  const char* name = is_start ? "start" : "goal";
  const std::string where = std::string(name) + " " + format_point(wx, wy);
  // Checked in continuous grid coordinates first: converting a NaN or a huge value to int is undefined.
  const double gx = geo.world_to_grid_x(wx), gy = geo.world_to_grid_y(wy);
  const bool inside = gx >= 0.0 && gy >= 0.0 && gx < geo.width && gy < geo.height;
  *cell = inside ? geo.world_to_cell(wx, wy) : CellIndex{-1, -1};
  if (!inside || !geo.contains(*cell)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, " is outside the map [%.3f, %.3f] x [%.3f, %.3f]", geo.origin_x,
                  geo.origin_x + geo.width_m(), geo.origin_y, geo.origin_y + geo.height_m());
    *why = where + buf;
    return is_start ? PlanStatus::kStartOutsideMap : PlanStatus::kGoalOutsideMap;
  }
  const std::size_t i = geo.index(*cell);
  if (cell_kind_[i] == kOccupied) {
    *why = where + " is in an occupied " + format_cell(*cell);
    return is_start ? PlanStatus::kStartInObstacle : PlanStatus::kGoalInObstacle;
  }
  if (cell_kind_[i] == kUnknown && params_.unknown_is_blocked) {
    *why = where + " is in an unknown " + format_cell(*cell) + " and unknown cells are blocked";
    return is_start ? PlanStatus::kStartInUnknown : PlanStatus::kGoalInUnknown;
  }
  if (step_factor_[i] <= 0.0f) {
    char buf[160];
    std::snprintf(buf, sizeof buf, " is %.3f m from the nearest obstacle, not more than the robot radius %.3f m",
                  distances_.at_index(i), params_.robot_radius_m);
    *why = where + " (" + format_cell(*cell) + ")" + buf;
    return is_start ? PlanStatus::kStartTooCloseToObstacle : PlanStatus::kGoalTooCloseToObstacle;
  }
  return PlanStatus::kFound;
}

bool AStarPlanner::recover(double wx, double wy, CellIndex* cell) const {
  const GridGeometry& geo = distances_.geometry();
  return nearest_cell(geo, geo.world_to_grid_x(wx), geo.world_to_grid_y(wy),
                      params_.start_recovery_radius_m / geo.meters_per_cell,
                      [this](int x, int y) { return traversable(x, y); }, cell, NearestTie::kLast);
}

PlanResult AStarPlanner::plan(double sx, double sy, double gx, double gy) {
  PlanResult r;
  plan(sx, sy, gx, gy, &r);
  return r;
}

void AStarPlanner::plan(double sx, double sy, double gx, double gy, PlanResult* out) {
  out->cells.clear();
  out->grid_length_m = 0.0;
  out->cost = 0.0;
  out->start_recovered = false;
  out->expansions = 0;
  out->message.clear();
  if (!has_map() || distances_.empty()) {
    out->status = PlanStatus::kNoMap;
    out->message = "no map";
    return;
  }
  std::string why;
  PlanStatus s = check_endpoint(sx, sy, true, &out->start_cell, &why);
  std::string recovery_note;
  if (s != PlanStatus::kFound && s != PlanStatus::kStartOutsideMap && params_.recover_start) {
    const CellIndex given = out->start_cell;
    if (recover(sx, sy, &out->start_cell)) {
      const GridGeometry& geo = distances_.geometry();
      char buf[200];
      std::snprintf(buf, sizeof buf, "; planning from the nearest safe %s, %.3f m away",
                    format_cell(out->start_cell).c_str(),
                    std::hypot(geo.cell_center_x(out->start_cell.x) - sx, geo.cell_center_y(out->start_cell.y) - sy));
      recovery_note = why + buf;
      out->start_recovered = true;
      s = PlanStatus::kFound;
    } else {
      out->start_cell = given;
      why += "; no safe cell within the start recovery radius";
    }
  }
  if (s != PlanStatus::kFound) {
    out->status = s;
    out->message = why;
    return;
  }
  s = check_endpoint(gx, gy, false, &out->goal_cell, &why);
  if (s != PlanStatus::kFound) {
    out->status = s;
    out->message = why;
    return;
  }
  search(out->start_cell, out->goal_cell, out);
  if (out->found()) {
    out->message = recovery_note;
  } else {
    out->status = PlanStatus::kNoPath;
    out->message = "no path from start " + format_point(sx, sy) + " to goal " + format_point(gx, gy) +
                   ": they lie in different free regions";
    if (!recovery_note.empty()) out->message += "; " + recovery_note;
  }
}

void AStarPlanner::search(CellIndex start, CellIndex goal, PlanResult* out) {
  const GridGeometry& geo = distances_.geometry();
  const int w = geo.width, h = geo.height;
  if (++stamp_ == 0) {  // the stamp wrapped: forget every old mark once
    for (Node& node : nodes_) node.stamp = 0u;
    stamp_ = 1;
  }
  const uint32_t stamp = stamp_;
  const int32_t s = static_cast<int32_t>(geo.index(start));
  const int32_t t = static_cast<int32_t>(geo.index(goal));
  const float* factor = step_factor_.data();
  out->status = PlanStatus::kNoPath;
  heap_.clear();
  out->expansions = 0;
  if (component_[s] != component_[t]) return;  // different regions: no path, no search needed
  nodes_[s] = Node{0.0, -1, 0, stamp};
  heap_.push_back({heuristic(start.x, start.y, goal.x, goal.y), 0.0f, s});
  std::size_t expansions = 0;
  bool reached = false;
  while (!heap_.empty()) {
    const int32_t cur = heap_[0].index;
    heap_pop();
    Node* const node = nodes_.data();
    node[cur].heap_pos = kClosed;
    ++expansions;
    if (cur == t) {
      reached = true;
      break;
    }
    const int x = cur % w, y = cur / w;
    const double g_cur = node[cur].g;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + dx_[k], ny = y + dy_[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const int32_t n = cur + offset_[k];
      const float fn = factor[n];
      Node& nb = node[n];
      const bool seen = nb.stamp == stamp;
      if (fn <= 0.0f || (seen && nb.heap_pos == kClosed)) continue;
      // Diagonal: both orthogonal neighbours must be traversable (no corner cutting).
      if (k >= 4 && (factor[cur + dx_[k]] <= 0.0f || factor[cur + dy_[k] * w] <= 0.0f)) continue;
      const double ng = g_cur + step_m_[k] * fn;
      if (!seen) {
        nb = Node{ng, cur, 0, stamp};
        heap_.push_back({ng + heuristic(nx, ny, goal.x, goal.y), static_cast<float>(ng), n});
        heap_sift_up(heap_.size() - 1);
      } else if (ng < nb.g) {  // a shorter way to a cell on the heap: decrease its key in place
        const std::size_t i = static_cast<std::size_t>(nb.heap_pos);
        heap_[i].f = ng + heuristic(nx, ny, goal.x, goal.y);
        heap_[i].g = static_cast<float>(ng);
        nb.g = ng;
        nb.parent = cur;
        heap_sift_up(i);
      }
    }
  }
  out->expansions = expansions;
  if (!reached) return;
  out->status = PlanStatus::kFound;
  out->cost = nodes_[t].g;
  for (int32_t c = t; c >= 0; c = nodes_[c].parent) out->cells.push_back(geo.cell_of_index(static_cast<std::size_t>(c)));
  std::reverse(out->cells.begin(), out->cells.end());
  int diagonal = 0, straight = 0;
  for (std::size_t i = 1; i < out->cells.size(); ++i) {
    const bool diag = out->cells[i].x != out->cells[i - 1].x && out->cells[i].y != out->cells[i - 1].y;
    diag ? ++diagonal : ++straight;
  }
  out->grid_length_m = straight * step_m_[0] + diagonal * step_m_[4];
}

}  // namespace botlab
