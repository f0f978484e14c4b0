#include "explore/explore_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/lcm_convert.hpp"
#include "common/time_utils.hpp"
#include "planning/exploration_status_msg.hpp"
#include "planning/path_msg.hpp"
#include "slam/map_metrics.hpp"
#include "slam/occupancy_grid_msg.hpp"
#include "slam/slam_lcm.hpp"

namespace botlab {

const char* to_string(ExploreSlamMode m) { return m == ExploreSlamMode::kFull ? "full" : "truth"; }

namespace {

SlamParams slam_params_for(const ExploreLoopParams& p) {
  SlamParams s = p.slam;
  s.mode = p.slam_mode == ExploreSlamMode::kFull ? SlamMode::kFullSlam : SlamMode::kMappingOnly;
  s.publish_pose = true;  // mapping-only: the pose used for each scan is the loop's SLAM_POSE
  s.initial_pose = Pose2D{};
  return s;
}

}  // namespace

ExploreLoop::ExploreLoop(World world, const ExploreLoopParams& params, ExploreTaps taps)
    : p_(params),
      taps_(std::move(taps)),
      truth_(world.ground_truth()),
      sim_(std::move(world), params.sim),
      planner_(params.explore.planner),
      ex_(params.explore.exploration,
          [this](const Pose2D& s, const Pose2D& g, const OccupancyGrid& m) {
            const PlannedPath pp = planner_.plan_on(m, s, g);
            return PathQueryResult{pp.result.found(), pp.poses, pp.result.message};
          }),
      controller_(params.controller) {
  if (!(p_.control_rate_hz > 0.0)) throw std::invalid_argument("control_rate_hz must be positive");
  if (!(p_.max_sim_s > 0.0)) throw std::invalid_argument("max_sim_s must be positive");
  // SLAM speaks plain types; the loop feeds and taps it in messages, as slam_main does (slam/slam_lcm.hpp).
  SlamMessageOutputs out;
  out.pose = [this](const pose_xyt_t& m, int64_t) { on_slam_pose(m); };
  out.map = [this](const occupancy_grid_t& m, int64_t) { on_slam_map(m); };
  out.warning = [](const std::string& w) { std::fprintf(stderr, "explore: SLAM: %s\n", w.c_str()); };
  slam_ = std::make_unique<SlamSystem>(slam_params_for(p_), message_outputs(std::move(out)));
}

void ExploreLoop::handle(const ExplorationStep& step, int64_t utime) {
  if (first_status_utime_ < 0) first_status_utime_ = step.status.utime;
  for (const auto& e : step.events) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "t=%.1f s: ", utime_to_seconds(utime - p_.sim.start_utime));
    r_.events.push_back(buf + e);
  }
  if (step.publish_path) {
    controller_.set_path(step.path);
    ++r_.paths;
    if (taps_.path) taps_.path(path_to_msg(step.path, utime));
  }
  if (taps_.status) taps_.status(exploration_status_to_msg(step.status));
  if (ex_.finished() && finish_utime_ < 0) finish_utime_ = utime;
}

void ExploreLoop::on_slam_pose(const pose_xyt_t& msg) {
  const TimedPose tp = timed_pose_from_msg(msg);
  pose_ = tp.pose;
  has_pose_ = true;
  slam_traj_.push_back(tp);
  if (taps_.slam_pose) taps_.slam_pose(msg);
  const auto it = true_at_scan_.find(tp.utime);
  if (it != true_at_scan_.end()) {
    true_traj_.push_back({tp.utime, it->second});
    r_.max_pose_error_m = std::max(r_.max_pose_error_m, distance(it->second, tp.pose));
    // The final error is the last scan's, scored as the maximum is (the robot may move after it).
    r_.final_true = it->second;
    r_.final_slam = tp.pose;
    scored_a_scan_ = true;
    true_at_scan_.erase(true_at_scan_.begin(), std::next(it));
  }
  // The controller takes the pose with the time it holds for (the scan's end: pose_time_offset_s = 0).
  controller_.set_pose(tp);
  // Full SLAM maps no scans of a standing robot: re-examine the last map now and then (lcm_exploration_node).
  const bool refeed = has_map_ && tp.utime - last_map_fed_utime_ >= seconds_to_utime(p_.map_refeed_s);
  if (refeed) last_map_fed_utime_ = tp.utime;
  if (!ex_.finished()) handle(ex_.update(tp.utime, &pose_, refeed ? &grid_ : nullptr), tp.utime);
}

void ExploreLoop::on_slam_map(const occupancy_grid_t& msg) {
  std::string error;
  if (!grid_from_msg(msg, &grid_, &error)) throw std::runtime_error("explore: SLAM map: " + error);
  if (taps_.slam_map && msg.utime - last_map_tap_utime_ >= seconds_to_utime(p_.log_map_period_s)) {
    taps_.slam_map(msg);
    last_map_tap_utime_ = msg.utime;
  }
  has_map_ = true;
  last_map_fed_utime_ = msg.utime;
  if (!ex_.finished()) handle(ex_.update(msg.utime, has_pose_ ? &pose_ : nullptr, &grid_), msg.utime);
}

void ExploreLoop::feed_sim_outputs() {
  SimOutputs out = sim_.take_outputs();
  const bool full = p_.slam_mode == ExploreSlamMode::kFull;
  // Poses first: SLAM processes a scan once its pose input (odometry, or the true poses) reaches its end.
  for (const TimedPose& o : out.odometry) {
    if (full) feed_odometry(*slam_, odometry_to_msg(o), o.utime);
    if (taps_.odometry) taps_.odometry(o);
  }
  for (const TimedPose& t : out.true_poses) {
    if (!full) feed_pose(*slam_, pose_to_msg(t), t.utime);
    if (taps_.true_pose) taps_.true_pose(t);
  }
  for (const SimCollision& c : out.collisions) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "t=%.1f s: COLLISION at (%.2f, %.2f, %.2f), command v %.2f w %.2f",
                  utime_to_seconds(c.utime - p_.sim.start_utime), c.pose.x, c.pose.y, c.pose.theta, c.cmd_v, c.cmd_w);
    r_.events.push_back(buf);
  }
  for (const SimScan& s : out.scans) {
    ++r_.scans;
    true_at_scan_[s.scan.utime] = s.true_end.pose;
    const lidar_t msg = scan_to_msg(s.scan);
    if (taps_.lidar) taps_.lidar(msg);
    feed_lidar(*slam_, msg, s.scan.utime);
  }
}

ExploreResult ExploreLoop::run() {
  const int64_t t0 = sim_.utime();
  const int64_t dt = std::max<int64_t>(1, seconds_to_utime(1.0 / p_.control_rate_hz));
  const int64_t t_max = t0 + seconds_to_utime(p_.max_sim_s);
  const int64_t tail = seconds_to_utime(p_.tail_s);
  handle(ex_.update(t0, nullptr, nullptr), t0);  // the first status: INITIALIZING
  const int64_t progress_period = seconds_to_utime(1.0);
  int64_t next_progress = t0 + progress_period;
  for (int64_t t = t0 + dt; t <= t_max; t += dt) {
    sim_.step_to(t);
    feed_sim_outputs();
    if (taps_.progress && t >= next_progress) {
      taps_.progress(utime_to_seconds(t - t0), to_string(ex_.status().state), r_.scans);
      next_progress += progress_period;
    }
    const ControllerOutput c = controller_.step(t);
    sim_.set_command(c.v, c.w);
    if (finish_utime_ >= 0 && t >= finish_utime_ + tail) break;
  }
  sim_.set_command(0.0, 0.0);

  const ExplorationStatus& st = ex_.status();
  r_.completed = st.state == ExplorationState::kCompleted && st.status == ExplorationStatusCode::kComplete;
  r_.final_state = to_string(st.state);
  r_.reason = finish_utime_ < 0 ? "timeout: not finished after " + std::to_string(p_.max_sim_s) + " s" : st.reason;
  const int64_t end = finish_utime_ >= 0 ? finish_utime_ : sim_.utime();
  r_.exploration_time_s = utime_to_seconds(end - (first_status_utime_ >= 0 ? first_status_utime_ : t0));
  r_.sim_time_s = utime_to_seconds(sim_.utime() - t0);
  const MapComparison mc = compare_maps(slam_->map(), truth_);
  r_.coverage = mc.coverage;
  r_.correlation = mc.correlation;
  OccupancyGrid observable = truth_;
  const std::vector<uint8_t> reach = reachable_free_cells(truth_);
  for (std::size_t i = 0; i < reach.size(); ++i)
    if (!reach[i] && observable.cells()[i] < 0) observable.cells()[i] = 0;
  r_.correlation_reachable = map_correlation(slam_->map(), observable);
  if (!scored_a_scan_) r_.final_true = sim_.true_pose(), r_.final_slam = pose_;
  r_.final_distance_m = std::hypot(r_.final_true.x, r_.final_true.y);
  r_.final_slam_distance_m = std::hypot(r_.final_slam.x, r_.final_slam.y);
  r_.final_pose_error_m = distance(r_.final_slam, r_.final_true);
  r_.collisions = sim_.collision_count();
  r_.distance_driven_m = sim_.distance_driven();
  if (taps_.slam_map) taps_.slam_map(grid_to_msg(slam_->map(), sim_.utime()));
  return r_;
}

}  // namespace botlab
