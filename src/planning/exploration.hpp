#pragma once
// Frontier exploration as a plain state machine (botlab's Task V states), driven by (time, pose, map)
// updates. It never reads a clock or touches LCM: motion_planner (or the in-process harness) feeds it
// SLAM_POSE / SLAM_MAP, publishes the status it returns on EXPLORATION_STATUS and the paths it returns on
// CONTROLLER_PATH. Path planning is injected (A* in production, a test double in tests).
//
//   INITIALIZING ──first map (with >= min_known_cells known) and pose──> EXPLORING_MAP
//   EXPLORING_MAP: go to the best frontier (path cost against gain), keep it until it is explored, reached,
//                  set aside or its path is blocked (then replan); none left ──> RETURNING_HOME
//   RETURNING_HOME: new frontiers appear ──> EXPLORING_MAP; within home_tolerance_m ──> COMPLETED
//   any moving state: no progress for no_progress_timeout_s, or home unplannable ──> FAILED (with a reason)
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "common/pose.hpp"
#include "planning/frontiers.hpp"
#include "slam/distance_field.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab {

// Same numbers as exploration_status_t's constants (exploration_status_msg.hpp converts).
enum class ExplorationState : int8_t {
  kInitializing = 0,
  kExploringMap = 1,
  kReturningHome = 2,
  kCompleted = 3,
  kFailed = 4,
};
enum class ExplorationStatusCode : int8_t { kInProgress = 0, kComplete = 1, kFailed = 2 };
const char* to_string(ExplorationState s);

struct ExplorationStatus {
  int64_t utime = 0;
  ExplorationState state = ExplorationState::kInitializing;
  ExplorationStatusCode status = ExplorationStatusCode::kInProgress;
  bool has_target = false;        // exploring a frontier: target_x/y is its position (middle cell)
  double target_x = 0.0, target_y = 0.0;
  std::string reason;             // why FAILED (or what the machine waits for), human-readable
};

// The injected planner: a path of poses from start to goal on the map, or found = false.
struct PathQueryResult {
  bool found = false;
  std::vector<Pose2D> path;       // start ... goal
  std::string reason;             // why not found (for the log)
};
using PathPlanner = std::function<PathQueryResult(const Pose2D& start, const Pose2D& goal, const OccupancyGrid& map)>;

struct ExplorationParams {
  FrontierParams frontiers;       // detection, safety radius and goal search (see frontiers.hpp)
  // The obstacle distances for the frontier search and the path check. Unknown counts as an obstacle,
  // as in the planner (botlab), so frontier goals are goals the planner accepts.
  DistanceFieldParams distance{.occupied_threshold = 0, .unknown_is_obstacle = true};

  // Target choice (explore_lite's cost): cost = cost_weight * path_cost_m - gain_weight * length_m,
  // lowest first. Path cost is the Dijkstra cost over safe cells (the A* cost without penalties).
  double cost_weight = 1.0;
  double gain_weight = 0.3;
  // Hysteresis: the current target is only abandoned for a better one when that one's cost is lower by
  // this much (metres); infinity = never: a target is kept until explored, reached, set aside or blocked.
  double switch_margin_m = std::numeric_limits<double>::infinity();
  // The target is explored when no frontier cell is left within this distance of its position.
  double target_match_radius_m = 0.35;
  // A frontier goal is reached when the robot is this close to it. Whether its frontier is still there is
  // judged on a map arriving at least reached_settle_s after that (maps lag the pose by a scan or two).
  double goal_reached_m = 0.15;
  double reached_settle_s = 0.5;
  // When a reached frontier is still there with its goal moved at least this far, the robot follows it
  // (the frontier receded as it was approached) at most max_goal_follows times; otherwise it is set aside.
  double follow_distance_m = 0.3;
  int max_goal_follows = 4;
  // Planning attempts per update (each failure sets that frontier aside), to bound an update's time.
  int max_plans_per_update = 5;

  // Set-aside frontiers, keyed by goal location: a frontier whose goal lies within blacklist_radius_m of a
  // set-aside goal is skipped, until the map around it changes by retry_changed_cells cells (free or
  // occupied counts within retry_window_m); after max_attempts set-asides at one place it stays aside.
  double blacklist_radius_m = 0.25;
  double retry_window_m = 1.0;
  int retry_changed_cells = 40;
  int max_attempts = 3;

  // Progress: the remaining path length must shrink by progress_distance_m. A target without that for
  // target_stall_s is set aside; with no progress at all (no approach, no target done) for
  // no_progress_timeout_s the exploration FAILS.
  double progress_distance_m = 0.10;
  double target_stall_s = 15.0;
  double no_progress_timeout_s = 60.0;

  // INITIALIZING lasts until a pose and a map with this many known cells arrive (the robot does not move
  // before the first scan is mapped); FAILED after init_timeout_s without them (0 = wait forever).
  int min_known_cells = 50;
  double init_timeout_s = 60.0;

  // Home: the start pose. COMPLETE when within home_tolerance_m (and, when home_heading_tolerance_rad is
  // positive, within that heading). Planning home fails more than max_home_plan_failures times: FAILED.
  Pose2D home{0.0, 0.0, 0.0};
  double home_tolerance_m = 0.025;   // the controller stops within 0.02 (ControllerParams::goal_tolerance_m)
  double home_heading_tolerance_rad = -1.0;
  int max_home_plan_failures = 5;
  // While returning home, frontiers that appear (the map grew) send the robot exploring again.
  bool resume_exploring_from_home = true;

  // The path is checked against each new map from the robot onwards every path_check_step_m; a sample
  // closer than path_block_distance_m to an obstacle (or in one) means the map changed under it: replan.
  double path_block_distance_m = 0.10;
  double path_check_step_m = 0.025;
};

struct SetAsideGoal {
  double goal_x = 0.0, goal_y = 0.0;   // the goal cell that was set aside
  double frontier_x = 0.0, frontier_y = 0.0;
  int attempts = 1;                    // how many times a goal here was set aside
  int64_t utime = 0;
  int window_free = 0, window_occupied = 0;  // the map around it when set aside (for the retry)
  std::string why;
};

// What one update returns: the status to publish, and a path when there is a new one.
struct ExplorationStep {
  ExplorationStatus status;
  bool publish_path = false;          // true: publish `path` on CONTROLLER_PATH (empty = stop)
  std::vector<Pose2D> path;
  std::vector<std::string> events;    // what happened in this update (transitions, set-asides), for logs
};

class Exploration {
 public:
  Exploration(const ExplorationParams& params, PathPlanner planner);

  // One update at time `utime` (microseconds, the caller's clock: message or simulated time). `pose`: the
  // latest pose estimate, or nullptr when none has arrived yet; `new_map`: a map that changed since the
  // last update, or nullptr. Frontiers are recomputed only on new maps.
  ExplorationStep update(int64_t utime, const Pose2D* pose, const OccupancyGrid* new_map);

  const ExplorationStatus& status() const { return status_; }
  ExplorationState state() const { return status_.state; }
  bool finished() const {
    return status_.state == ExplorationState::kCompleted || status_.state == ExplorationState::kFailed;
  }
  const FrontierSet& frontiers() const { return frontiers_; }   // of the last map
  const std::vector<Pose2D>& path() const { return path_; }     // the path last sent
  const std::vector<SetAsideGoal>& set_aside() const { return set_aside_; }
  const ExplorationParams& params() const { return p_; }
  bool has_goal() const { return target_.active; }
  Pose2D goal() const { return target_.goal; }

 private:
  struct Target {
    bool active = false;
    bool home = false;
    Pose2D goal;
    double frontier_x = 0.0, frontier_y = 0.0;
    int follows = 0;
    int64_t reached_utime = -1;  // when the robot first stood at the goal (-1: not yet)
  };

  void take_map(const OccupancyGrid& map);
  void refresh_frontiers();
  void explore(int64_t utime, bool map_changed, ExplorationStep* step);
  void return_home(int64_t utime, bool map_changed, ExplorationStep* step);
  bool choose_target(int64_t utime, ExplorationStep* step);
  bool plan_to(int64_t utime, const Pose2D& goal, ExplorationStep* step);
  void start_home(int64_t utime, ExplorationStep* step);
  void set_goal_aside(const Target& t, int64_t utime, const std::string& why, ExplorationStep* step);
  bool is_set_aside(double goal_x, double goal_y) const;
  const Frontier* match_target() const;
  bool path_blocked() const;
  double remaining_path_m() const;
  void track_progress(int64_t utime);
  void reset_progress(int64_t utime);
  void finish(ExplorationState state, ExplorationStatusCode code, const std::string& reason,
              ExplorationStep* step);
  void count_window(double x, double y, int* free_cells, int* occupied_cells) const;
  void fill_status(int64_t utime);

  ExplorationParams p_;
  PathPlanner planner_;
  ExplorationStatus status_;

  bool has_map_ = false, has_pose_ = false;
  OccupancyGrid map_;
  std::vector<CellClass> classes_;
  DistanceField dist_;
  int known_cells_ = 0;
  bool frontiers_stale_ = true;
  FrontierSet frontiers_;
  Pose2D pose_;

  Target target_;
  std::vector<Pose2D> path_;
  std::vector<SetAsideGoal> set_aside_;
  int home_plan_failures_ = 0;
  bool in_margin_reported_ = false;   // the "robot in an obstacle margin" event was given (once per episode)

  int64_t first_utime_ = -1;
  int64_t last_progress_utime_ = 0;   // any progress (approach or a target done)
  int64_t last_approach_utime_ = 0;   // approach toward the current goal
  double best_remaining_m_ = std::numeric_limits<double>::infinity();
};

}  // namespace botlab
