#include "planning/motion_planner.hpp"

#include <cmath>
#include <limits>

namespace botlab {

namespace {

// The closest point of segment a-b to p, and its distance.
Pose2D project_on_segment(const Pose2D& a, const Pose2D& b, const Pose2D& p, double* dist) {
  const double vx = b.x - a.x, vy = b.y - a.y;
  const double len2 = vx * vx + vy * vy;
  double t = len2 > 0.0 ? ((p.x - a.x) * vx + (p.y - a.y) * vy) / len2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  const Pose2D q{a.x + t * vx, a.y + t * vy, a.theta};
  *dist = std::hypot(p.x - q.x, p.y - q.y);
  return q;
}

}  // namespace

ParamSchema motion_planner_param_schema(MotionPlannerParams* p) {
  ParamSchema s;
  s.add_all("astar", astar_param_schema(&p->astar));
  s.add("prune_clearance_m", &p->prune_clearance_m,
        "pruned straight segments keep more than this from obstacles (negative: the robot radius), m")
      .add("replan_on_map_change", &p->replan_on_map_change, "plan again when a new map arrives")
      .add("goal_tolerance_m", &p->goal_tolerance_m, "within this of the goal it is done: no more replanning, m",
           non_negative());
  return s;
}

const char* to_string(PlanReason r) {
  switch (r) {
    case PlanReason::kNewGoal: return "new_goal";
    case PlanReason::kMapChanged: return "map_changed";
    case PlanReason::kRetry: return "retry";
  }
  return "unknown";
}

MotionPlanner::MotionPlanner(const MotionPlannerParams& params) : params_(params), planner_(params.astar) {}

double MotionPlanner::prune_clearance() const {
  return params_.prune_clearance_m >= 0.0 ? params_.prune_clearance_m : params_.astar.robot_radius_m;
}

std::optional<PlannedPath> MotionPlanner::on_map(const OccupancyGrid& grid) {
  const bool changed = planner_.set_map(grid);
  if (!goal_ || !pose_ || !params_.replan_on_map_change) return std::nullopt;
  if (path_.empty()) return plan_now(PlanReason::kNewGoal);  // the goal came before the first map
  if (!changed) return std::nullopt;
  if (last_failed_) return plan_now(PlanReason::kRetry);
  if (!rest_of_path_clear()) return plan_now(PlanReason::kMapChanged);
  return std::nullopt;
}

std::optional<PlannedPath> MotionPlanner::on_pose(const Pose2D& pose) {
  pose_ = pose;
  if (goal_ && std::hypot(goal_->x - pose.x, goal_->y - pose.y) <= params_.goal_tolerance_m && !path_.empty()) {
    goal_.reset();  // arrived: the controller finishes, the planner stops replanning
    return std::nullopt;
  }
  if (goal_ && path_.empty() && has_map()) return plan_now(PlanReason::kNewGoal);
  return std::nullopt;
}

std::optional<PlannedPath> MotionPlanner::set_goal(const Pose2D& goal) {
  goal_ = goal;
  path_.clear();
  last_failed_ = false;
  if (!has_map() || !pose_) return std::nullopt;
  return plan_now(PlanReason::kNewGoal);
}

void MotionPlanner::clear_goal() {
  goal_.reset();
  path_.clear();
  last_failed_ = false;
}

PlannedPath MotionPlanner::plan_between(const Pose2D& start, const Pose2D& goal, PlanReason reason) {
  PlannedPath out;
  out.reason = reason;
  planner_.plan(start.x, start.y, goal.x, goal.y, &out.result);
  PruneParams prune;
  prune.clearance_m = prune_clearance();
  const std::optional<double> heading = params_.use_goal_heading ? std::optional<double>(goal.theta) : std::nullopt;
  out.poses = make_path(out.result, planner_.distances(), start, goal, heading, prune);
  return out;
}

PlannedPath MotionPlanner::plan_on(const OccupancyGrid& map, const Pose2D& start, const Pose2D& goal) {
  if (&map != &planner_.map()) planner_.set_map(map);
  return plan_between(start, goal);
}

std::optional<PlannedPath> MotionPlanner::plan_now(PlanReason reason) {
  PlannedPath out = plan_between(*pose_, *goal_, reason);
  path_ = out.poses;
  last_failed_ = !out.result.found();
  last_recovered_ = out.result.start_recovered;
  return out;
}

bool MotionPlanner::rest_of_path_clear() const {
  if (path_.size() < 2 || !pose_) return true;
  // The segment the robot is on: the one nearest to it.
  std::size_t seg = 0;
  double best = std::numeric_limits<double>::infinity();
  Pose2D from = path_[0];
  for (std::size_t i = 0; i + 1 < path_.size(); ++i) {
    double d = 0.0;
    const Pose2D q = project_on_segment(path_[i], path_[i + 1], *pose_, &d);
    if (d < best) {
      best = d;
      seg = i;
      from = q;
    }
  }
  const double clearance = prune_clearance();
  // A recovered start's first leg leaves an obstacle margin by design: it is not checked.
  const bool skip_first = seg == 0 && last_recovered_;
  if (!skip_first && !segment_is_clear(planner_.distances(), from.x, from.y, path_[seg + 1].x, path_[seg + 1].y, clearance)) {
    return false;
  }
  for (std::size_t i = seg + 1; i + 1 < path_.size(); ++i) {
    if (!segment_is_clear(planner_.distances(), path_[i].x, path_[i].y, path_[i + 1].x, path_[i + 1].y, clearance)) {
      return false;
    }
  }
  return true;
}

}  // namespace botlab
