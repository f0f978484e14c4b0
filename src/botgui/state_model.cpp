#include "botgui/state_model.hpp"

#include <algorithm>
#include <cmath>

#include "botgui/frontier_layer.hpp"
#include "slam/occupancy_grid_msg.hpp"

namespace botlab::gui {

const char* pose_source_name(PoseSource s) {
  switch (s) {
    case PoseSource::kTrue: return "TRUE_POSE";
    case PoseSource::kOdometry: return "ODOMETRY";
    case PoseSource::kSlam: return "SLAM_POSE";
  }
  return "?";
}

const char* exploration_state_name(int state) {
  static const char* names[kNumExplorationStates] = {"Initializing", "Exploring map", "Returning home",
                                                     "Completed exploration", "Failed exploration"};
  return state >= 0 && state < kNumExplorationStates ? names[state] : "Unknown state";
}

const char* exploration_status_name(int status) {
  switch (status) {
    case exploration_status_t::STATUS_IN_PROGRESS: return "in progress";
    case exploration_status_t::STATUS_COMPLETE: return "complete";
    case exploration_status_t::STATUS_FAILED: return "failed";
  }
  return "unknown status";
}

StateModel::StateModel(StateModelParams params) : params_(params) {
  if (params_.compute_frontiers) frontier_finder_ = [](const OccupancyGrid& g) { return frontier_layer_cells(g); };
  for (auto& track : state_.poses) track.recent = PoseBuffer({params_.recent_poses, params_.scan_pose_margin_us});
}

void StateModel::note_event_time(int64_t utime) {
  if (state_.messages == 0) state_.first_event_utime = utime;
  state_.last_event_utime = std::max(state_.last_event_utime, utime);
  ++state_.messages;
}

void StateModel::on_pose_stream_restart(PoseSource source) {
  state_.poses[static_cast<int>(source)].recent.clear();
}

void StateModel::on_map(const occupancy_grid_t& msg) {
  OccupancyGrid grid;
  std::string error;
  if (!grid_from_msg(msg, &grid, &error)) return reject("map rejected: " + error);
  state_.map = std::move(grid);
  state_.map_utime = msg.utime;
  ++state_.map_version;
  if (frontier_finder_) {
    state_.frontier_cells = frontier_finder_(*state_.map);
    ++state_.frontier_version;
  }
}

void StateModel::on_frontiers(std::vector<CellIndex> cells) {
  state_.frontier_cells = std::move(cells);
  ++state_.frontier_version;
}

void StateModel::on_scan(const lidar_t& msg) {
  LaserScan scan;
  std::string error;
  if (!scan_from_msg(msg, params_.scan_import, &scan, &error)) return reject("scan rejected: " + error);
  state_.scan = std::move(scan);
}

void StateModel::on_pose(PoseSource source, const TimedPose& p) {
  if (!std::isfinite(p.pose.x) || !std::isfinite(p.pose.y) || !std::isfinite(p.pose.theta)) {
    return reject(std::string(pose_source_name(source)) + " rejected: pose is not finite");
  }
  PoseTrack& track = state_.poses[static_cast<int>(source)];
  if (!track.first) track.first = p;
  track.latest = p;
  ++track.count;
  track.recent.add(p);  // out-of-order poses are shown as latest but not used for interpolation

  const bool keep = track.trace.empty() ||
                    distance(track.trace.back(), p.pose) >= params_.trace_min_step_m ||
                    std::abs(angle_diff(p.pose.theta, track.trace.back().theta)) >= params_.trace_min_turn_rad;
  if (keep) track.trace.push_back(p.pose);
  if (track.trace.size() > params_.trace_max_points) {
    track.trace.erase(track.trace.begin(), track.trace.begin() + track.trace.size() / 10);
  }

  // Fix the odometry alignment once, from the first moment both channels have a pose.
  const auto& odo = state_.poses[static_cast<int>(PoseSource::kOdometry)].latest;
  const auto& truth = state_.poses[static_cast<int>(PoseSource::kTrue)].latest;
  if (!state_.odometry_to_true && odo && truth) {
    state_.odometry_to_true = compose(truth->pose, inverse(odo->pose));
  }
}

void StateModel::on_particles(const particles_t& msg) {
  const std::size_t n = std::min<std::size_t>(std::max(0, msg.num_particles), msg.particles.size());
  state_.particles.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = msg.particles[i].pose;
    state_.particles[i] = {{p.x, p.y, wrap_angle(p.theta)}, msg.particles[i].weight};
  }
  state_.particles_utime = msg.utime;
}

void StateModel::on_path(const robot_path_t& msg) {
  const std::size_t n = std::min<std::size_t>(std::max(0, msg.path_length), msg.path.size());
  state_.path.clear();
  state_.path_not_found = (n == 1);  // botlab: a path of length 1 means no path was found
  if (n < 2) return;
  for (std::size_t i = 0; i < n; ++i) state_.path.push_back({msg.path[i].x, msg.path[i].y, msg.path[i].theta});
}

void StateModel::on_status(const exploration_status_t& msg) {
  ExplorationInfo& e = state_.exploration;
  e.valid = true;
  e.state = msg.state;
  e.status = msg.status;
  e.has_target = msg.has_target && std::isfinite(msg.target_x) && std::isfinite(msg.target_y);
  e.target_x = msg.target_x;
  e.target_y = msg.target_y;
}

void StateModel::clear_traces() {
  for (auto& track : state_.poses) track.trace.clear();
}

Pose2D odometry_display_transform(const GuiState& s, bool align_odometry) {
  return align_odometry && s.odometry_to_true ? *s.odometry_to_true : Pose2D{};
}

std::optional<Pose2D> display_pose(const GuiState& s, PoseSource source, bool align_odometry) {
  const auto& latest = s.poses[static_cast<int>(source)].latest;
  if (!latest) return std::nullopt;
  if (source != PoseSource::kOdometry) return latest->pose;
  return compose(odometry_display_transform(s, align_odometry), latest->pose);
}

bool place_latest_scan(const GuiState& s, bool align_odometry, std::vector<WorldRay>* rays, PoseSource* used) {
  rays->clear();
  if (!s.scan || s.scan->size() == 0) return false;
  const LaserScan& scan = *s.scan;
  for (PoseSource src : {PoseSource::kSlam, PoseSource::kTrue, PoseSource::kOdometry}) {
    const PoseBuffer& buf = s.poses[static_cast<int>(src)].recent;
    const auto start = buf.at(scan.start_utime());
    const auto end = buf.at(scan.end_utime());
    if (!start || !end) continue;
    Pose2D end_pose = *end;
    if (src == PoseSource::kOdometry) end_pose = compose(odometry_display_transform(s, align_odometry), end_pose);
    std::vector<ScanRay> local;
    build_moving_scan(scan, *start, *end, MovingScanParams{}, &local);
    rays->reserve(local.size());
    for (const ScanRay& r : local) rays->push_back(place_ray(r, end_pose));
    if (used != nullptr) *used = src;
    return true;
  }
  return false;
}

}  // namespace botlab::gui
