#pragma once
// The motion planner's logic as a plain class (no LCM, no clock): it takes maps, poses and goals and
// says when a path is to be published. lcm_motion_planner.* wires it to SLAM_MAP, SLAM_POSE, the goal
// channel and CONTROLLER_PATH.
//
// Behaviour: a goal is planned for as soon as a map and a pose are known. When a new map changes the
// obstacles (the distance grid is recomputed), the rest of the current path -- from the robot's
// projection on it to the goal -- is checked again; if it is no longer clear, or when the last attempt
// found no path, the planner replans from the current pose. A failed plan publishes a path of length 1
// (the current pose, botlab's "no path"). Reaching the goal (within goal_tolerance_m) ends replanning.
// An exploration mode (its own issue) drives this class through set_goal() / plan_between().
#include <optional>
#include <string>
#include <vector>

#include "common/param_schema.hpp"
#include "common/pose.hpp"
#include "planning/astar.hpp"
#include "planning/path_pruning.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab {

struct MotionPlannerParams {
  AStarParams astar = default_astar();  // A* (robot radius, obstacle cost, unknown cells, start recovery)
  // Pruned segments keep more than this from obstacles; a negative value means the robot radius.
  double prune_clearance_m = -1.0;
  bool use_goal_heading = true;         // the last pose takes the goal's theta (else the last segment's)
  bool replan_on_map_change = true;
  double goal_tolerance_m = 0.1;        // within this of the goal, the goal is done: no more replanning

  // The planner's A* defaults: those of AStarParams, but drift may put the start in a margin, so a
  // start near an obstacle is planned from the nearest safe cell.
  static AStarParams default_astar() {
    AStarParams p;
    p.recover_start = true;
    return p;
  }
};

// Every field by name ("astar.*" for the search), with its doc and valid range.
ParamSchema motion_planner_param_schema(MotionPlannerParams* p);

enum class PlanReason { kNewGoal, kMapChanged, kRetry };
const char* to_string(PlanReason r);

struct PlannedPath {
  std::vector<Pose2D> poses;  // the pruned path; a single pose (the start) when no path was found
  PlanResult result;          // A*'s answer: status, reason, cell path, lengths
  PlanReason reason = PlanReason::kNewGoal;
};

class MotionPlanner {
 public:
  explicit MotionPlanner(const MotionPlannerParams& params = {});

  // A new map. Returns a path when it made the planner replan.
  std::optional<PlannedPath> on_map(const OccupancyGrid& grid);
  // A new pose estimate. Returns a path when it let a pending goal be planned.
  std::optional<PlannedPath> on_pose(const Pose2D& pose);
  // A new goal (replaces the old one). Returns a path when a map and a pose are known.
  std::optional<PlannedPath> set_goal(const Pose2D& goal);
  void clear_goal();

  // Plans between two poses on the current map without changing the goal or the current path.
  PlannedPath plan_between(const Pose2D& start, const Pose2D& goal, PlanReason reason = PlanReason::kNewGoal);
  // The same on a given map (it becomes the current map; its distances are recomputed only if its
  // obstacles changed). The shape of exploration's injected PathPlanner:
  //   [&mp](const Pose2D& s, const Pose2D& g, const OccupancyGrid& m) { auto p = mp.plan_on(m, s, g); ... }
  PlannedPath plan_on(const OccupancyGrid& map, const Pose2D& start, const Pose2D& goal);
  // True when the current path, from the robot's projection on it to its end, is clear of obstacles.
  bool rest_of_path_clear() const;

  bool has_map() const { return planner_.has_map(); }
  bool has_pose() const { return pose_.has_value(); }
  const std::optional<Pose2D>& goal() const { return goal_; }
  const std::optional<Pose2D>& pose() const { return pose_; }
  const std::vector<Pose2D>& current_path() const { return path_; }
  const AStarPlanner& astar() const { return planner_; }
  const MotionPlannerParams& params() const { return params_; }
  double prune_clearance() const;

 private:
  std::optional<PlannedPath> plan_now(PlanReason reason);

  MotionPlannerParams params_;
  AStarPlanner planner_;
  PlanResult scratch_;
  std::optional<Pose2D> pose_;
  std::optional<Pose2D> goal_;
  std::vector<Pose2D> path_;  // the last published path (empty: none yet)
  bool last_failed_ = false;
  bool last_recovered_ = false;
};

}  // namespace botlab
