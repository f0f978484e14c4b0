#include "planning/exploration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace botlab {
namespace {

std::string fmt(const char* format, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), format, a, b);
  return buf;
}

double seconds_between(int64_t later, int64_t earlier) { return static_cast<double>(later - earlier) * 1e-6; }

// Distance from p to segment ab, and where the foot of the perpendicular lies (0..1 along ab).
double point_segment(const Pose2D& p, const Pose2D& a, const Pose2D& b, double* along) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  *along = t;
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

// The segment of `path` nearest `p` (index of its first pose) and the fraction along it.
std::size_t nearest_segment(const std::vector<Pose2D>& path, const Pose2D& p, double* along) {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  *along = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    double t = 0.0;
    const double d = point_segment(p, path[i], path[i + 1], &t);
    if (d < best_d) {
      best_d = d;
      best = i;
      *along = t;
    }
  }
  return best;
}

}  // namespace

const char* to_string(ExplorationState s) {
  switch (s) {
    case ExplorationState::kInitializing: return "INITIALIZING";
    case ExplorationState::kExploringMap: return "EXPLORING_MAP";
    case ExplorationState::kReturningHome: return "RETURNING_HOME";
    case ExplorationState::kCompleted: return "COMPLETED_EXPLORATION";
    case ExplorationState::kFailed: return "FAILED_EXPLORATION";
  }
  return "?";
}

Exploration::Exploration(const ExplorationParams& params, PathPlanner planner)
    : p_(params), planner_(std::move(planner)) {
  status_.reason = "waiting for the first map and pose";
}

ExplorationStep Exploration::update(int64_t utime, const Pose2D* pose, const OccupancyGrid* new_map) {
  ExplorationStep step;
  if (first_utime_ < 0) first_utime_ = utime;
  if (pose) {
    pose_ = *pose;
    has_pose_ = true;
  }
  const bool map_changed = new_map != nullptr;
  if (new_map) take_map(*new_map);

  switch (status_.state) {
    case ExplorationState::kInitializing:
      if (has_map_ && has_pose_ && known_cells_ >= p_.min_known_cells) {
        status_.state = ExplorationState::kExploringMap;
        status_.reason.clear();
        step.events.push_back("first map and pose: exploring");
        last_progress_utime_ = utime;
        reset_progress(utime);
        explore(utime, true, &step);
      } else if (p_.init_timeout_s > 0.0 && seconds_between(utime, first_utime_) >= p_.init_timeout_s) {
        finish(ExplorationState::kFailed, ExplorationStatusCode::kFailed,
               fmt("no map with %.0f known cells and pose after %.1f s", p_.min_known_cells, p_.init_timeout_s),
               &step);
      } else {
        status_.reason = !has_map_ ? "waiting for the first map" : !has_pose_ ? "waiting for the first pose"
                                                                              : "waiting for a map with known cells";
      }
      break;
    case ExplorationState::kExploringMap: explore(utime, map_changed, &step); break;
    case ExplorationState::kReturningHome: return_home(utime, map_changed, &step); break;
    case ExplorationState::kCompleted:
    case ExplorationState::kFailed: break;
  }

  const bool moving = status_.state == ExplorationState::kExploringMap ||
                      status_.state == ExplorationState::kReturningHome;
  if (moving && seconds_between(utime, last_progress_utime_) > p_.no_progress_timeout_s) {
    finish(ExplorationState::kFailed, ExplorationStatusCode::kFailed,
           fmt("no progress for %.1f s (in ", p_.no_progress_timeout_s, 0.0) + to_string(status_.state) + ")", &step);
  }
  fill_status(utime);
  step.status = status_;
  return step;
}

void Exploration::take_map(const OccupancyGrid& map) {
  map_ = map;
  classes_ = classify_cells(map_, p_.frontiers);
  dist_ = DistanceField(map_, p_.distance);
  known_cells_ = static_cast<int>(std::count_if(classes_.begin(), classes_.end(),
                                                [](CellClass c) { return c != CellClass::kUnknown; }));
  has_map_ = true;
  frontiers_stale_ = true;
}

void Exploration::refresh_frontiers() {
  if (!has_map_ || !has_pose_ || !frontiers_stale_) return;
  frontiers_ = find_frontiers(map_, dist_, pose_, p_.frontiers);
  frontiers_stale_ = false;
}

void Exploration::explore(int64_t utime, bool map_changed, ExplorationStep* step) {
  if (map_changed) {
    refresh_frontiers();
    const ReachMap& r = frontiers_.reach;
    const GridGeometry& rg = r.geometry;
    const bool in_margin = r.start_adjusted && rg.contains(r.robot_cell) &&
                           dist_.at_index(rg.index(r.robot_cell)) < p_.frontiers.robot_radius_m;
    if (in_margin && !in_margin_reported_) {
      // Drift put the robot in an obstacle's margin: say so; paths are costed from the nearest safe cell.
      const GridGeometry& g = r.geometry;
      step->events.push_back(fmt("robot in an obstacle margin: frontier costs start at the nearest safe cell (%.2f, %.2f)",
                                 g.cell_center_x(r.start_cell.x), g.cell_center_y(r.start_cell.y)));
    } else if (!r.start_valid && !in_margin_reported_) {
      step->events.push_back(fmt("no safe cell within reach of the robot at (%.2f, %.2f): no frontier is reachable",
                                 pose_.x, pose_.y));
    }
    in_margin_reported_ = in_margin || !r.start_valid;
  }
  track_progress(utime);
  if (target_.active) {
    const Frontier* f = match_target();
    if (!f) {
      step->events.push_back(fmt("target (%.2f, %.2f) explored", target_.frontier_x, target_.frontier_y));
      target_.active = false;
      last_progress_utime_ = utime;
    } else if (!f->has_goal) {
      step->events.push_back(fmt("target (%.2f, %.2f) no longer reachable", target_.frontier_x, target_.frontier_y));
      target_.active = false;
    } else if (distance(pose_, target_.goal) <= p_.goal_reached_m &&
               (target_.reached_utime < 0 || seconds_between(utime, target_.reached_utime) < p_.reached_settle_s ||
                !map_changed)) {
      // At the goal: wait for maps made from here before judging whether the frontier can be seen.
      if (target_.reached_utime < 0) {
        target_.reached_utime = utime;
        last_progress_utime_ = utime;  // arriving is progress; waiting (for maps that may not come) is not
      }
      last_approach_utime_ = utime;
    } else if (distance(pose_, target_.goal) <= p_.goal_reached_m) {
      last_progress_utime_ = utime;
      target_.reached_utime = -1;
      const double moved = std::hypot(f->goal_x - pose_.x, f->goal_y - pose_.y);
      if (moved >= p_.follow_distance_m && target_.follows < p_.max_goal_follows &&
          !is_set_aside(f->goal_x, f->goal_y)) {
        // The frontier receded as the robot came: follow it to its new goal (the same frontier, no switch).
        ++target_.follows;
        target_.goal = {f->goal_x, f->goal_y, std::atan2(f->middle_y - f->goal_y, f->middle_x - f->goal_x)};
        target_.frontier_x = f->middle_x;
        target_.frontier_y = f->middle_y;
        step->events.push_back(fmt("frontier receded: following it to (%.2f, %.2f)", f->goal_x, f->goal_y));
        if (!plan_to(utime, target_.goal, step)) {
          set_goal_aside(target_, utime, "no path to the receded frontier", step);
          target_.active = false;
        }
      } else {
        set_goal_aside(target_, utime, "goal reached but the frontier is still there (not observable)", step);
        target_.active = false;
      }
    } else if (seconds_between(utime, last_approach_utime_) > p_.target_stall_s) {
      set_goal_aside(target_, utime, fmt("no progress toward it for %.1f s", p_.target_stall_s, 0.0), step);
      target_.active = false;
    } else if (map_changed && path_blocked()) {
      step->events.push_back("the map changed under the path: replanning");
      if (!plan_to(utime, target_.goal, step)) {
        set_goal_aside(target_, utime, "path blocked and no new path", step);
        target_.active = false;
      }
    } else if (map_changed && std::isfinite(p_.switch_margin_m)) {
      // Optional switch to a much better frontier (off by default: see switch_margin_m).
      const double current = p_.cost_weight * f->path_cost_m - p_.gain_weight * f->length_m;
      for (const Frontier& o : frontiers_.frontiers) {
        if (!o.has_goal || &o == f || is_set_aside(o.goal_x, o.goal_y)) continue;
        const double c = p_.cost_weight * o.path_cost_m - p_.gain_weight * o.length_m;
        if (c + p_.switch_margin_m < current) {
          step->events.push_back("a much better frontier appeared: switching");
          target_.active = false;
          break;
        }
      }
    }
  }
  if (!target_.active) choose_target(utime, step);
}

bool Exploration::choose_target(int64_t utime, ExplorationStep* step) {
  refresh_frontiers();
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < frontiers_.frontiers.size(); ++i) {
    const Frontier& f = frontiers_.frontiers[i];
    if (!f.has_goal || is_set_aside(f.goal_x, f.goal_y)) continue;
    order.push_back({p_.cost_weight * f.path_cost_m - p_.gain_weight * f.length_m, i});
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  int plans = 0;
  for (const auto& [cost, i] : order) {
    const Frontier& f = frontiers_.frontiers[i];
    Target t;
    t.active = true;
    t.goal = {f.goal_x, f.goal_y, std::atan2(f.middle_y - f.goal_y, f.middle_x - f.goal_x)};
    t.frontier_x = f.middle_x;
    t.frontier_y = f.middle_y;
    if (is_set_aside(f.goal_x, f.goal_y)) continue;  // set aside earlier in this loop
    if (distance(pose_, t.goal) <= p_.goal_reached_m) {
      // The robot stands on the goal and still sees the frontier: nothing more to see from here.
      set_goal_aside(t, utime, "goal at the robot but the frontier is still there", step);
      continue;
    }
    if (plans >= p_.max_plans_per_update) return false;  // keep exploring: the next update goes on
    ++plans;
    target_ = t;
    if (plan_to(utime, t.goal, step)) {
      step->events.push_back(fmt("new target: frontier at (%.2f, %.2f)", f.middle_x, f.middle_y) +
                             fmt(", goal (%.2f, %.2f)", f.goal_x, f.goal_y));
      return true;
    }
    set_goal_aside(t, utime, "the planner found no path", step);
    target_.active = false;
  }
  start_home(utime, step);
  return false;
}

bool Exploration::plan_to(int64_t utime, const Pose2D& goal, ExplorationStep* step) {
  PathQueryResult r = planner_ ? planner_(pose_, goal, map_) : PathQueryResult{};
  if (!r.found || r.path.empty()) {
    step->events.push_back(fmt("no path to (%.2f, %.2f): ", goal.x, goal.y) + r.reason);
    return false;
  }
  path_ = std::move(r.path);
  step->publish_path = true;
  step->path = path_;
  reset_progress(utime);
  return true;
}

void Exploration::start_home(int64_t utime, ExplorationStep* step) {
  const int left = static_cast<int>(frontiers_.frontiers.size());
  step->events.push_back(fmt("no frontier left to explore (%.0f kept frontiers without a usable goal): ", left, 0.0) +
                         "returning home");
  status_.state = ExplorationState::kReturningHome;
  target_ = Target{};
  target_.active = true;
  target_.home = true;
  target_.goal = p_.home;
  path_.clear();
  reset_progress(utime);
  if (!plan_to(utime, p_.home, step)) {
    ++home_plan_failures_;
    step->publish_path = true;  // stop while there is no way home
    step->path.clear();
  }
}

void Exploration::return_home(int64_t utime, bool map_changed, ExplorationStep* step) {
  if (map_changed) {
    refresh_frontiers();
    if (p_.resume_exploring_from_home) {
      bool any = false;
      for (const Frontier& f : frontiers_.frontiers)
        if (f.has_goal && !is_set_aside(f.goal_x, f.goal_y) && distance(pose_, {f.goal_x, f.goal_y, 0}) > p_.goal_reached_m)
          any = true;
      if (any) {
        step->events.push_back("new frontiers appeared: exploring again");
        status_.state = ExplorationState::kExploringMap;
        target_ = Target{};
        choose_target(utime, step);
        return;
      }
    }
  }
  track_progress(utime);
  const double d = distance(pose_, p_.home);
  const bool heading_ok = p_.home_heading_tolerance_rad <= 0.0 ||
                          std::fabs(angle_diff(pose_.theta, p_.home.theta)) <= p_.home_heading_tolerance_rad;
  if (d <= p_.home_tolerance_m && heading_ok) {
    finish(ExplorationState::kCompleted, ExplorationStatusCode::kComplete, "", step);
    return;
  }
  const bool stalled = seconds_between(utime, last_approach_utime_) > p_.target_stall_s / 3.0;
  const bool need_plan = path_.empty() ? (map_changed || stalled) : ((map_changed && path_blocked()) || stalled);
  if (!need_plan) return;
  step->events.push_back(path_.empty() ? "retrying the path home" : stalled ? "stalled: replanning home"
                                                                            : "the map changed under the path home: replanning");
  if (plan_to(utime, p_.home, step)) return;
  last_approach_utime_ = utime;  // wait before the next stalled retry
  path_.clear();
  step->publish_path = true;
  step->path.clear();
  if (++home_plan_failures_ > p_.max_home_plan_failures) {
    finish(ExplorationState::kFailed, ExplorationStatusCode::kFailed,
           fmt("home (%.2f, %.2f) is unreachable: the planner failed ", p_.home.x, p_.home.y) +
               std::to_string(home_plan_failures_) + " times",
           step);
  }
}

void Exploration::set_goal_aside(const Target& t, int64_t utime, const std::string& why, ExplorationStep* step) {
  if (t.home) return;
  SetAsideGoal* entry = nullptr;
  for (SetAsideGoal& e : set_aside_)
    if (std::hypot(e.goal_x - t.goal.x, e.goal_y - t.goal.y) < p_.blacklist_radius_m) entry = &e;
  if (entry) {
    ++entry->attempts;
  } else {
    set_aside_.push_back({});
    entry = &set_aside_.back();
    entry->goal_x = t.goal.x;
    entry->goal_y = t.goal.y;
  }
  entry->frontier_x = t.frontier_x;
  entry->frontier_y = t.frontier_y;
  entry->utime = utime;
  entry->why = why;
  count_window(entry->goal_x, entry->goal_y, &entry->window_free, &entry->window_occupied);
  step->events.push_back(fmt("set aside frontier at (%.2f, %.2f): ", t.frontier_x, t.frontier_y) + why +
                         " (attempt " + std::to_string(entry->attempts) + ")");
}

bool Exploration::is_set_aside(double gx, double gy) const {
  for (const SetAsideGoal& e : set_aside_) {
    if (std::hypot(e.goal_x - gx, e.goal_y - gy) >= p_.blacklist_radius_m) continue;
    if (e.attempts >= p_.max_attempts) return true;
    int free_cells = 0, occupied = 0;
    count_window(e.goal_x, e.goal_y, &free_cells, &occupied);
    const int changed = std::abs(free_cells - e.window_free) + std::abs(occupied - e.window_occupied);
    if (changed < p_.retry_changed_cells) return true;  // the map around it has not changed: still aside
  }
  return false;
}

void Exploration::count_window(double x, double y, int* free_cells, int* occupied_cells) const {
  *free_cells = *occupied_cells = 0;
  if (!has_map_) return;
  const GridGeometry& g = map_.geometry();
  const CellIndex c = g.world_to_cell(x, y);
  const int r = static_cast<int>(std::ceil(p_.retry_window_m / g.meters_per_cell));
  for (int yy = std::max(0, c.y - r); yy <= std::min(g.height - 1, c.y + r); ++yy)
    for (int xx = std::max(0, c.x - r); xx <= std::min(g.width - 1, c.x + r); ++xx) {
      const CellClass k = classes_[g.index(xx, yy)];
      *free_cells += k == CellClass::kFree;
      *occupied_cells += k == CellClass::kOccupied;
    }
}

const Frontier* Exploration::match_target() const {
  const double r2 = p_.target_match_radius_m * p_.target_match_radius_m;
  const GridGeometry& g = map_.geometry();
  for (const Frontier& f : frontiers_.frontiers) {
    for (const CellIndex& c : f.cells) {
      const double dx = g.cell_center_x(c.x) - target_.frontier_x, dy = g.cell_center_y(c.y) - target_.frontier_y;
      if (dx * dx + dy * dy <= r2) return &f;
    }
  }
  return nullptr;
}

bool Exploration::path_blocked() const {
  if (path_.size() < 2 || !has_map_) return false;
  const GridGeometry& g = map_.geometry();
  double along = 0.0;
  const std::size_t first = nearest_segment(path_, pose_, &along);
  // Samples within the robot's radius of where it stands are skipped: drift may put the robot itself in
  // an obstacle's margin, and the planner plans out of it; that is no reason to replan at every map.
  const double skip = p_.frontiers.robot_radius_m;
  for (std::size_t i = first; i + 1 < path_.size(); ++i) {
    const Pose2D& a = path_[i];
    const Pose2D& b = path_[i + 1];
    const double len = distance(a, b);
    const int n = std::max(1, static_cast<int>(std::ceil(len / p_.path_check_step_m)));
    for (int k = (i == first ? static_cast<int>(along * n) : 0); k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const double x = a.x + t * (b.x - a.x), y = a.y + t * (b.y - a.y);
      if (std::hypot(x - pose_.x, y - pose_.y) < skip) continue;
      const CellIndex c = g.world_to_cell(x, y);
      if (!g.contains(c)) continue;
      const std::size_t idx = g.index(c);
      if (classes_[idx] == CellClass::kOccupied || dist_.at_index(idx) < p_.path_block_distance_m) return true;
    }
  }
  return false;
}

double Exploration::remaining_path_m() const {
  if (path_.empty()) return std::numeric_limits<double>::infinity();
  if (path_.size() == 1) return distance(pose_, path_[0]);
  double along = 0.0;
  const std::size_t i = nearest_segment(path_, pose_, &along);
  double rem = (1.0 - along) * distance(path_[i], path_[i + 1]);
  for (std::size_t k = i + 1; k + 1 < path_.size(); ++k) rem += distance(path_[k], path_[k + 1]);
  // Off the path, the way back to it counts too.
  double t = 0.0;
  rem += point_segment(pose_, path_[i], path_[i + 1], &t);
  return rem;
}

void Exploration::track_progress(int64_t utime) {
  if (!target_.active || path_.empty()) return;
  const double rem = remaining_path_m();
  if (rem <= best_remaining_m_ - p_.progress_distance_m) {
    best_remaining_m_ = rem;
    last_approach_utime_ = utime;
    last_progress_utime_ = utime;
  }
}

void Exploration::reset_progress(int64_t utime) {
  best_remaining_m_ = remaining_path_m();
  last_approach_utime_ = utime;
}

void Exploration::finish(ExplorationState state, ExplorationStatusCode code, const std::string& reason,
                         ExplorationStep* step) {
  status_.state = state;
  status_.status = code;
  status_.reason = reason;
  target_ = Target{};
  path_.clear();
  step->publish_path = true;  // an empty path: the controller stops
  step->path.clear();
  step->events.push_back(std::string(to_string(state)) + (reason.empty() ? "" : ": " + reason));
}

void Exploration::fill_status(int64_t utime) {
  status_.utime = utime;
  const bool exploring = status_.state == ExplorationState::kExploringMap && target_.active && !target_.home;
  status_.has_target = exploring;
  status_.target_x = exploring ? target_.frontier_x : 0.0;
  status_.target_y = exploring ? target_.frontier_y : 0.0;
  if (status_.state == ExplorationState::kExploringMap || status_.state == ExplorationState::kReturningHome) {
    status_.status = ExplorationStatusCode::kInProgress;
  }
}

}  // namespace botlab
