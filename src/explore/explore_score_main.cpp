// explore_score: the Challenge's criteria from a recorded exploration log (scripts/explore.sh).
//   explore_score LOG TRUTH.map [--json OUT] [--collisions N] [--require-complete]
// Exploration time: from the simulator's first TRUE_POSE (the simulator starts last, when the planner already
// publishes INITIALIZING) to the first EXPLORATION_STATUS with STATUS_COMPLETE, on the messages' own (simulated)
// clock. Map measures: the last SLAM_MAP against TRUTH.map. Final distance: the last TRUE_POSE to (0,0).
// Pose error: each SLAM_POSE against TRUE_POSE interpolated to its time (docs/design.md 7, without the start
// alignment: both start at the origin); the final error is the last estimate's, so the max includes it.
// Wall time: the span of the logger's receive stamps over the same TRUE_POSEs as the simulated time.
// Collisions are not in the log: the script counts the simulator's reports and passes --collisions.
#include <cmath>
#include <fstream>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcmtypes/exploration_status_t.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>

#include "common/atomic_file.hpp"
#include "common/channels.hpp"
#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "common/time_utils.hpp"
#include "explore/explore_report.hpp"
#include "planning/exploration.hpp"
#include "slam/map_file.hpp"
#include "slam/map_metrics.hpp"
#include "slam/occupancy_grid_msg.hpp"
#include "slam/trajectory_metrics.hpp"

int main(int argc, char** argv) {
  using namespace botlab;
  CLI::App app{"Scores an exploration run from its LCM log against the ground-truth map"};
  std::string log_path, truth_path, json_path;
  ChannelNames ch;
  ExploreResult r;
  bool require_complete = false;
  app.add_option("log", log_path, "LCM log of the run")->required()->check(CLI::ExistingFile);
  app.add_option("truth", truth_path, "ground-truth .map")->required()->check(CLI::ExistingFile);
  app.add_option("--json", json_path, "write the result as JSON here");
  app.add_option("--collisions", r.collisions, "collisions the simulator reported")->check(CLI::NonNegativeNumber);
  app.add_flag("--require-complete", require_complete, "exit 1 unless the log holds STATUS_COMPLETE");
  add_channel_flags(app, ch);
  CLI11_PARSE(app, argc, argv);

  OccupancyGrid truth, map;
  bool have_map = false, have_true = false, have_slam = false;
  int64_t first_true = -1, last_true = 0, complete_utime = -1, failed_utime = -1;
  int64_t first_true_logged = 0, last_true_logged = 0;  // the logger's (wall clock) stamps
  int8_t last_state = 0;
  TimedPose prev_true{}, last_slam{};
  std::vector<TimedPose> true_traj, slam_traj;
  try {
    truth = load_map(truth_path);
    LogReader reader(log_path);
    reader.on<pose_xyt_t>(ch.true_pose, [&](const pose_xyt_t& m, int64_t logged) {
      const TimedPose p = timed_pose_from_msg(m);
      if (first_true < 0) {
        first_true = p.utime;
        first_true_logged = logged;
      }
      last_true_logged = logged;
      true_traj.push_back(p);
      if (have_true) r.distance_driven_m += std::hypot(p.pose.x - prev_true.pose.x, p.pose.y - prev_true.pose.y);
      prev_true = p;
      have_true = true;
      last_true = p.utime;
    });
    reader.on<pose_xyt_t>(ch.slam_pose, [&](const pose_xyt_t& m, int64_t) {
      last_slam = timed_pose_from_msg(m);
      slam_traj.push_back(last_slam);
      have_slam = true;
    });
    reader.on<lidar_t>(ch.lidar, [&](const lidar_t&, int64_t) { ++r.scans; });
    reader.on<robot_path_t>(ch.controller_path, [&](const robot_path_t&, int64_t) { ++r.paths; });
    reader.on<occupancy_grid_t>(ch.slam_map, [&](const occupancy_grid_t& m, int64_t) {
      std::string err;
      if (grid_from_msg(m, &map, &err)) have_map = true;
    });
    reader.on<exploration_status_t>(ch.exploration_status, [&](const exploration_status_t& m, int64_t) {
      last_state = m.state;
      if (m.status == exploration_status_t::STATUS_COMPLETE && complete_utime < 0) complete_utime = m.utime;
      if (m.status == exploration_status_t::STATUS_FAILED && failed_utime < 0) failed_utime = m.utime;
    });
    reader.run();
  } catch (const std::exception& e) {
    std::cerr << "explore_score: " << e.what() << "\n";
    return 2;
  }
  if (!have_map || !have_true) {
    std::cerr << "explore_score: " << log_path << " holds no " << (have_map ? ch.true_pose : ch.slam_map) << "\n";
    return 2;
  }
  r.completed = complete_utime >= 0;
  r.final_state = to_string(static_cast<ExplorationState>(last_state));
  if (!r.completed) r.reason = failed_utime >= 0 ? "FAILED" : "no STATUS_COMPLETE in the log";
  const int64_t end = r.completed ? complete_utime : (failed_utime >= 0 ? failed_utime : last_true);
  r.exploration_time_s = utime_to_seconds(end - first_true);
  r.sim_time_s = utime_to_seconds(last_true - first_true);
  r.wall_time_s = utime_to_seconds(last_true_logged - first_true_logged);
  const MapComparison mc = compare_maps(map, truth);
  r.coverage = mc.coverage;
  r.correlation = mc.correlation;
  OccupancyGrid observable = truth;
  const std::vector<uint8_t> reach = reachable_free_cells(truth);
  for (std::size_t i = 0; i < reach.size(); ++i)
    if (!reach[i] && observable.cells()[i] < 0) observable.cells()[i] = 0;
  r.correlation_reachable = map_correlation(map, observable);
  r.final_true = prev_true.pose;
  r.final_distance_m = std::hypot(prev_true.pose.x, prev_true.pose.y);
  if (have_slam) {
    r.final_slam = last_slam.pose;
    r.final_slam_distance_m = std::hypot(last_slam.pose.x, last_slam.pose.y);
    TrajectoryErrorParams ep;
    ep.align_start = false;
    const TrajectoryErrors errors = trajectory_errors(slam_traj, true_traj, ep);
    if (!errors.per_pose.empty()) {
      r.final_pose_error_m = errors.per_pose.back().position_m;
      r.max_pose_error_m = errors.stats.max_m;
    }
  }
  if (!json_path.empty()) {
    try {
      write_file_atomic(json_path, result_to_json(r).dump(2) + "\n");  // whole or not at all, checked
    } catch (const std::exception& e) {
      std::cerr << "explore_score: " << e.what() << "\n";
      return 2;
    }
  }
  std::cout << result_to_text(log_path, r);
  return (require_complete && !r.completed) ? 1 : 0;
}
