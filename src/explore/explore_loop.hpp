#pragma once
// The closed exploration loop in one process, deterministic, on simulated time, as fast as the machine
// allows: MbotSim (src/sim) -> SlamSystem (full SLAM, or mapping-only from the true poses) -> Exploration +
// MotionPlanner (A*) -> MotionController -> MbotSim. The same libraries the LCM processes run
// (scripts/explore.sh); here messages are handed over in time order with no transport delay.
//
//   ExploreLoop loop(load_world("data/worlds/maze.world"), ExploreLoopParams{});
//   ExploreResult r = loop.run();          // r.completed, r.exploration_time_s, r.coverage, ...
//
// No files, no clock: explore_bench (explore_bench_main.cpp) writes the map, TUM files and LCM log through
// the taps below (explore_log.hpp).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <lcmtypes/exploration_status_t.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>

#include "mbot/motion_controller.hpp"
#include "planning/exploration_defaults.hpp"
#include "sim/mbot_sim.hpp"
#include "slam/occupancy_grid.hpp"
#include "slam/slam_system.hpp"

namespace botlab {

enum class ExploreSlamMode {
  kFull,   // SLAM estimates pose and map from LIDAR + ODOMETRY (the Challenge)
  kTruth,  // mapping-only from the simulator's true poses (a perfect localizer: isolates exploration)
};
const char* to_string(ExploreSlamMode m);

struct ExploreLoopParams {
  SimParams sim;                     // seed, lidar, odometry noise (scale_odometry_error for studies)
  ExploreSlamMode slam_mode = ExploreSlamMode::kFull;
  SlamParams slam;                   // mode is set from slam_mode
  ExploreSettings explore = default_explore_settings();
  ControllerParams controller;       // pose_time_offset_s = 0: the simulator stamps scans at their end
  double control_rate_hz = 50.0;     // motion_controller's MBOT_MOTOR_COMMAND rate
  double max_sim_s = 1200.0;         // give up (FAILED "timeout") after this much simulated time
  double tail_s = 0.5;               // simulate this long after COMPLETE/FAILED (the robot settles)
  double log_map_period_s = 1.0;     // SLAM_MAP tap rate (the loop itself sees every map)
  double map_refeed_s = 1.0;         // as motion_planner --explore: no new map this long, re-examine the last
};

struct ExploreResult {
  bool completed = false;            // COMPLETED_EXPLORATION with STATUS_COMPLETE
  std::string final_state;           // exploration state name
  std::string reason;                // why it FAILED (or "timeout")
  double exploration_time_s = 0.0;   // simulated s from the first status message to COMPLETE (or the end)
  double sim_time_s = 0.0;
  double coverage = 0.0;             // of the reachable free truth cells (map_metrics.hpp)
  double correlation = 0.0;          // map correlation against the truth (docs/design.md 7: all cells known in both)
  // The same against the observable truth: the truth's free cells not reachable from the start (behind the
  // outer walls, inside thick walls) made unknown. One-cell walls get range noise pushed through them, which
  // the plain correlation scores against "free" cells the robot can never see (the shipped worlds' walls are
  // 15 cm thick, so there the two figures nearly agree).
  double correlation_reachable = 0.0;
  double final_distance_m = 0.0;     // true robot position to (0,0) at the end
  double final_slam_distance_m = 0.0;  // SLAM's estimate to (0,0) at the end
  double final_pose_error_m = 0.0;   // SLAM's estimate against the truth at the end
  double max_pose_error_m = 0.0;     // over the scans
  int collisions = 0;
  double distance_driven_m = 0.0;
  int scans = 0;
  int paths = 0;
  double wall_time_s = 0.0;          // filled by the caller (the library reads no clock)
  Pose2D final_true, final_slam;
  std::vector<std::string> events;   // the exploration's events, "t=12.3 s: ..."
};

// Everything the loop produces, as botlab messages with their utimes, for a log or a viewer (unset = dropped).
struct ExploreTaps {
  std::function<void(const lidar_t&)> lidar;
  std::function<void(const TimedPose&)> odometry;
  std::function<void(const TimedPose&)> true_pose;
  std::function<void(const pose_xyt_t&)> slam_pose;
  std::function<void(const occupancy_grid_t&)> slam_map;   // every log_map_period_s, and the final map
  std::function<void(const robot_path_t&)> path;
  std::function<void(const exploration_status_t&)> status;
  // Once per simulated second, for a progress display: the simulated seconds, the exploration state, the scans.
  std::function<void(double sim_s, const std::string& state, int scans)> progress;
};

class ExploreLoop {
 public:
  // `world`: the simulated world; its ground truth scores the map. Throws std::invalid_argument on bad params.
  ExploreLoop(World world, const ExploreLoopParams& params, ExploreTaps taps = {});
  ExploreLoop(const ExploreLoop&) = delete;             // SLAM and the planner call back into this object
  ExploreLoop& operator=(const ExploreLoop&) = delete;
  ExploreResult run();

  const OccupancyGrid& map() const { return slam_->map(); }
  const SlamSystem& slam() const { return *slam_; }
  const OccupancyGrid& truth() const { return truth_; }
  // SLAM's pose at each scan (utime = the scan's end) and the true pose at the same times.
  const std::vector<TimedPose>& slam_trajectory() const { return slam_traj_; }
  const std::vector<TimedPose>& true_trajectory() const { return true_traj_; }

 private:
  void feed_sim_outputs();
  void on_slam_pose(const pose_xyt_t& msg);
  void on_slam_map(const occupancy_grid_t& msg);
  void handle(const ExplorationStep& step, int64_t utime);

  ExploreLoopParams p_;
  ExploreTaps taps_;
  OccupancyGrid truth_;
  MbotSim sim_;
  std::unique_ptr<SlamSystem> slam_;
  MotionPlanner planner_;
  Exploration ex_;
  MotionController controller_;
  OccupancyGrid grid_;
  Pose2D pose_;
  bool has_pose_ = false;
  bool has_map_ = false;
  int64_t last_map_fed_utime_ = 0;
  int64_t first_status_utime_ = -1, finish_utime_ = -1, last_map_tap_utime_ = 0;
  std::vector<TimedPose> slam_traj_, true_traj_;
  std::map<int64_t, Pose2D> true_at_scan_;  // true pose at each scan end, by the scan utime
  bool scored_a_scan_ = false;              // a SLAM pose met its scan's true pose
  ExploreResult r_;
};

}  // namespace botlab
