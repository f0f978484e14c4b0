#pragma once
// What the viewer shows, as plain values: the latest map, scan, particles, path, exploration status and
// the pose traces. StateModel (state_model.hpp) fills it from messages; the drawing code (draw.hpp) reads
// it. The live window and the headless renderer share both.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/grid_geometry.hpp"
#include "common/laser_scan.hpp"
#include "common/pose.hpp"
#include "common/pose_buffer.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab::gui {

// The pose channels the viewer traces. Index into GuiState::poses.
enum class PoseSource : int { kTrue = 0, kOdometry = 1, kSlam = 2 };
constexpr int kNumPoseSources = 3;
const char* pose_source_name(PoseSource s);  // "TRUE_POSE", "ODOMETRY", "SLAM_POSE"

struct PoseTrack {
  std::vector<Pose2D> trace;       // decimated history, for drawing (cleared by "clear traces")
  PoseBuffer recent;               // recent timed poses, to place scans at their own time
  std::optional<TimedPose> first;  // the first pose ever received
  std::optional<TimedPose> latest;
  int64_t count = 0;               // poses received
};

struct Particle {
  Pose2D pose;
  double weight = 0.0;
};

struct ExplorationInfo {
  bool valid = false;   // an exploration_status_t has arrived
  int state = 0;        // exploration_status_t::STATE_*
  int status = 0;       // exploration_status_t::STATUS_*
  bool has_target = false;
  double target_x = 0.0, target_y = 0.0;
};
const char* exploration_state_name(int state);    // "Initializing", "Exploring map", ...
const char* exploration_status_name(int status);  // "in progress", "complete", "failed"
constexpr int kNumExplorationStates = 5;

struct GuiState {
  std::optional<OccupancyGrid> map;
  int64_t map_utime = 0;
  uint64_t map_version = 0;              // bumped on every new map (drawing caches key on it)
  std::vector<CellIndex> frontier_cells; // cells of the map's frontiers (empty when unknown)
  uint64_t frontier_version = 0;

  std::optional<LaserScan> scan;         // the latest scan
  std::array<PoseTrack, kNumPoseSources> poses;
  // The ODOMETRY frame -> TRUE_POSE frame transform, fixed by the first pose pair seen on both channels
  // (the robot's odometry starts at (0, 0, 0) wherever the motion-capture frame puts it).
  std::optional<Pose2D> odometry_to_true;

  std::vector<Particle> particles;
  int64_t particles_utime = 0;
  std::vector<Pose2D> path;              // the latest robot_path_t (empty: none or "no path found")
  bool path_not_found = false;           // the planner sent a path of length 1
  ExplorationInfo exploration;
  std::optional<Pose2D> last_goal;       // the last goal the viewer sent

  int64_t first_event_utime = 0;         // log / receive time of the first and latest messages
  int64_t last_event_utime = 0;
  int64_t messages = 0;
  std::string last_error;                // the latest rejected message, for the status panel
};

}  // namespace botlab::gui
