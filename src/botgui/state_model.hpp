#pragma once
// The viewer's state model: turns messages into the plain GuiState the drawing code reads. It takes
// decoded messages and never touches an LCM connection (lcm_feed.hpp and lcm_log_replay.hpp feed it).
#include <functional>
#include <string>
#include <vector>

#include <lcmtypes/exploration_status_t.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/particles_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>

#include "botgui/gui_state.hpp"
#include "common/lcm_convert.hpp"
#include "slam/moving_laser_scan.hpp"

namespace botlab::gui {

struct StateModelParams {
  double trace_min_step_m = 0.01;        // a trace point is kept when the robot moved this far...
  double trace_min_turn_rad = 0.05;      // ...or turned this much since the last kept point
  std::size_t trace_max_points = 200000; // older trace points are dropped beyond this
  std::size_t recent_poses = 4000;       // timed poses kept per channel for placing scans
  int64_t scan_pose_margin_us = 500000;  // a scan may use a pose up to this far past a buffer's ends
  ScanImportParams scan_import;          // how lidar_t messages are checked and normalised
  bool compute_frontiers = true;         // compute frontier cells of every map (frontier_layer.hpp)
};

// Computes frontier cells from a map (by default frontier_layer_cells: src/planning's frontier library).
using FrontierFinder = std::function<std::vector<CellIndex>(const OccupancyGrid&)>;

class StateModel {
 public:
  explicit StateModel(StateModelParams params = {});

  void on_map(const occupancy_grid_t& msg);
  void on_scan(const lidar_t& msg);
  void on_pose(PoseSource source, const TimedPose& pose);
  void on_pose(PoseSource source, const pose_xyt_t& msg) { on_pose(source, timed_pose_from_msg(msg)); }
  void on_odometry(const odometry_t& msg) { on_pose(PoseSource::kOdometry, timed_pose_from_msg(msg)); }
  void on_particles(const particles_t& msg);
  void on_path(const robot_path_t& msg);
  void on_status(const exploration_status_t& msg);
  // Frontier cells given directly (replaces those of the finder until the next map).
  void on_frontiers(std::vector<CellIndex> cells);
  void on_goal_sent(const Pose2D& goal) { state_.last_goal = goal; }
  // The log or receive time of a message, for the time shown and --at.
  void note_event_time(int64_t utime);
  // A pose stream restarted elsewhere in time (common/stream_clock.hpp): its timed poses on the old clock
  // are forgotten, so scans are placed with the new ones.
  void on_pose_stream_restart(PoseSource source);
  // A message the live feed refused (its stamp is an outlier of its stream): shown as the last error.
  void on_refused(const std::string& what) { reject(what); }

  void clear_traces();
  void set_frontier_finder(FrontierFinder finder) { frontier_finder_ = std::move(finder); }

  const GuiState& state() const { return state_; }

 private:
  void reject(const std::string& what) { state_.last_error = what; }
  StateModelParams params_;
  GuiState state_;
  FrontierFinder frontier_finder_;
};

// The ODOMETRY -> world transform to draw with: the odometry_to_true alignment when asked for and known,
// else the identity (odometry drawn in its own frame, as botlab did).
Pose2D odometry_display_transform(const GuiState& s, bool align_odometry);

// The latest pose of a source in the display frame (odometry transformed as above).
std::optional<Pose2D> display_pose(const GuiState& s, PoseSource source, bool align_odometry);

// Places the beams of the latest scan in the world with the moving laser scan, from the poses of the best
// source at the scan's start and end (SLAM_POSE, else TRUE_POSE, else ODOMETRY). Returns false when there
// is no scan or no pose near its time. *used names the source used.
bool place_latest_scan(const GuiState& s, bool align_odometry, std::vector<WorldRay>* rays, PoseSource* used);

}  // namespace botlab::gui
