#include "slam/slam_system.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/angles.hpp"
#include "slam/filter_slam.hpp"
#include "slam/localizer.hpp"
#include "slam/mapping_only_estimator.hpp"
#include "slam/scan_match_estimator.hpp"

namespace botlab {

namespace {
PoseBufferParams pose_buffer_params(const SlamParams& p) {
  PoseBufferParams b;
  b.capacity = p.pose_buffer_capacity;
  b.max_extrapolation_us = p.pose_tolerance_us;
  return b;
}

// Throws std::invalid_argument for parameters no mode can run with.
void validate(const SlamParams& p) {
  if (p.pf.num_particles <= 0)
    throw std::invalid_argument("the particle count must be positive (got " + std::to_string(p.pf.num_particles) + ")");
  const GridGeometry& g = p.map_geometry;
  if (p.map_grows) {
    if (!(g.meters_per_cell > 0.0) || !std::isfinite(g.meters_per_cell) || !std::isfinite(p.map_block_m) ||
        p.map_block_m < g.meters_per_cell || p.map_max_cells == 0)
      throw std::invalid_argument("a growing map needs a positive cell size and a block of at least one cell (cell " +
                                  std::to_string(g.meters_per_cell) + " m, block " + std::to_string(p.map_block_m) +
                                  " m)");
  } else if (g.width <= 0 || g.height <= 0 || !(g.meters_per_cell > 0.0))
    throw std::invalid_argument("map size must be positive (width " + std::to_string(g.width) + ", height " +
                                std::to_string(g.height) + ", cell " + std::to_string(g.meters_per_cell) + " m)");
  if (p.mapping.hit_odds < 0 || p.mapping.miss_odds < 0 || p.mapping.hit_odds > 127 || p.mapping.miss_odds > 127)
    throw std::invalid_argument("hit and miss odds must lie in [0, 127]");
  if (!(p.mapping.max_range_m > 0.0f)) throw std::invalid_argument("max range must be positive");
  validate(p.slam_loop);
}

std::unique_ptr<SlamEstimator> make_estimator(const SlamParams& p, OccupancyGrid fixed_map) {
  switch (p.mode) {
    case SlamMode::kMappingOnly: return std::make_unique<MappingOnlyEstimator>(p);
    case SlamMode::kLocalizationOnly: return std::make_unique<Localizer>(p, std::move(fixed_map));
    case SlamMode::kFullSlam:
      if (p.front_end == SlamFrontEnd::kScanMatch) return std::make_unique<ScanMatchEstimator>(p);
      return std::make_unique<FilterSlam>(p);
  }
  throw std::invalid_argument("unknown SLAM mode");
}
}  // namespace

SlamSystem::SlamSystem(const SlamParams& params, SlamOutputs outputs)
    : params_(params),
      out_(std::move(outputs)),
      poses_(pose_buffer_params(params)),
      odometry_(pose_buffer_params(params)),
      odometry_continuity_(params.odometry_continuity),
      lidar_clock_(params.stream_clock),
      odometry_clock_(params.stream_clock),
      pose_clock_(params.stream_clock) {
  OccupancyGrid fixed_map;
  if (params_.mode == SlamMode::kLocalizationOnly) {
    if (params_.localization_map.geometry().num_cells() == 0)
      throw std::invalid_argument("localization-only needs a map (localization_map is empty)");
    params_.map_geometry = params_.localization_map.geometry();
    params_.map_grows = false;  // the map file as given
    fixed_map = std::move(params_.localization_map);
    params_.localization_map = OccupancyGrid();  // one copy is enough
  }
  validate(params_);
  estimator_ = make_estimator(params_, std::move(fixed_map));
  // The fixed map is published once (at the first scan, or at finish).
  map_dirty_ = params_.mode == SlamMode::kLocalizationOnly;
}

const FilterQuality& SlamSystem::filter_quality() const {
  static const FilterQuality kNone;
  const FilterQuality* q = estimator_->filter_quality();
  return q ? *q : kNone;
}

void SlamSystem::warn_once(const std::string& key, const std::string& text) {
  if (std::find(warned_.begin(), warned_.end(), key) != warned_.end()) return;
  warned_.push_back(key);
  if (out_.warning) out_.warning(text);
}

void SlamSystem::on_stream_restart(const char* stream, int64_t utime) {
  ++stats_.stream_restarts;
  warn_once(std::string("restart-") + stream,
            std::string("the ") + stream + " stream restarted at utime " + std::to_string(utime) +
                " (a replayed log or a rebooted source): followed from here (further restarts are counted)");
  // Scans waiting for poses of the old stream will not get them.
  stats_.scans_without_pose += static_cast<int64_t>(pending_.size());
  pending_.clear();
}

bool SlamSystem::accept_scan_stamp(int64_t utime, int64_t event_utime) {
  const StampVerdict v = lidar_clock_.check(utime, event_utime);
  if (v == StampVerdict::kOutlier) {
    ++stats_.scans_stamp_outliers;
    warn_once("scan-stamp", "lidar scan at utime " + std::to_string(utime) +
                                " is far from the scan stream's recent stamps; skipped (further ones are "
                                "counted in the summary)");
    return false;
  }
  if (v == StampVerdict::kRestart) {
    have_scan_ = false;
    have_accepted_scan_ = false;
    on_stream_restart("lidar", utime);
  }
  return true;
}

void SlamSystem::on_scan_dropped(int64_t utime, int64_t event_utime) {
  ++stats_.scans_received;
  ++stats_.scans_dropped_busy;
  if (!accept_scan_stamp(utime, event_utime)) return;
  last_scan_msg_utime_ = utime;
  have_scan_ = true;
}

void SlamSystem::on_scan(const ScanMessage& msg, int64_t event_utime) {
  ++stats_.scans_received;
  LaserScan scan;
  if (!import_scan(msg, event_utime, &scan)) return;
  queue_scan(std::move(scan));
  process_ready(event_utime, false);
}

bool SlamSystem::import_scan(const ScanMessage& msg, int64_t event_utime, LaserScan* scan) {
  if (!accept_scan_stamp(msg.utime, event_utime)) return false;
  ScanImportParams ip = params_.scan_import;
  if (params_.measure_scan_period && have_scan_) {
    // In doubles: absurd stamps (a corrupt message) would overflow the int64 difference.
    const double dt = (static_cast<double>(msg.utime) - static_cast<double>(last_scan_msg_utime_)) * 1e-6;
    if (dt >= params_.min_measured_period_s && dt <= params_.max_measured_period_s) ip.scan_period_s = dt;
  }
  last_scan_msg_utime_ = msg.utime;
  have_scan_ = true;
  std::string error;
  if (!scan_from_message(msg, ip, scan, &error)) {
    ++stats_.scans_rejected;
    warn_once("bad-scan", "lidar scan at utime " + std::to_string(msg.utime) + " skipped: " + error +
                              " (further bad scans are counted in the summary)");
    return false;
  }
  if (have_accepted_scan_ && msg.utime <= last_accepted_scan_utime_) {
    // Time went backwards (a replayed or restarted source): the filter must not move back along the odometry.
    ++stats_.scans_out_of_order;
    warn_once("scan-order", "lidar scan at utime " + std::to_string(msg.utime) +
                                " is not after the previous scan (time went backwards); skipped (further "
                                "ones are counted in the summary)");
    return false;
  }
  last_accepted_scan_utime_ = msg.utime;
  have_accepted_scan_ = true;
  stats_.last_scan_period_s = ip.scan_period_s;
  return true;
}

void SlamSystem::queue_scan(LaserScan scan) {
  if (!has_returns(scan)) {
    // Processed all the same (localization follows odometry through it), but neither weighted nor mapped.
    ++stats_.scans_without_returns;
    warn_once("no-returns", "lidar scan at utime " + std::to_string(scan.utime) +
                                " has no valid beam (all NaN, zero or out of range): the pose follows "
                                "odometry until scans return (the count is in the summary)");
  }
  pending_.push_back(std::move(scan));
  while (pending_.size() > params_.max_pending_scans) {
    pending_.pop_front();
    ++stats_.scans_overflowed;
    warn_once("overflow", "scans are arriving without poses to place them; the oldest are dropped");
  }
}

void SlamSystem::on_pose(const TimedPose& pose, int64_t event_utime) {
  ++stats_.poses_received;
  if (params_.mode != SlamMode::kMappingOnly) return;  // the estimators make their own poses
  const StampVerdict v = pose_clock_.check(pose.utime, event_utime);
  if (v == StampVerdict::kOutlier) {
    ++stats_.poses_stamp_outliers;
    warn_once("pose-stamp", "pose at utime " + std::to_string(pose.utime) +
                                " is far from the pose stream's recent stamps; ignored (further ones are counted)");
    return;
  }
  if (v == StampVerdict::kRestart) {
    poses_.clear();
    on_stream_restart("pose", pose.utime);
  }
  if (!poses_.add(pose)) {
    ++stats_.poses_out_of_order;
    return;
  }
  process_ready(event_utime, false);
}

void SlamSystem::on_odometry(const TimedPose& odometry, int64_t event_utime) {
  ++stats_.odometry_received;
  const StampVerdict v = odometry_clock_.check(odometry.utime, event_utime);
  if (v == StampVerdict::kOutlier) {
    ++stats_.odometry_stamp_outliers;
    warn_once("odometry-stamp", "odometry at utime " + std::to_string(odometry.utime) +
                                    " is far from the odometry stream's recent stamps; ignored (further ones "
                                    "are counted in the summary)");
    return;
  }
  if (v == StampVerdict::kRestart) {
    // The new stream goes on from the last continuous pose (no motion across the restart).
    odometry_.clear();
    odometry_continuity_.restart();
    on_stream_restart("odometry", odometry.utime);
  }
  bool jumped = false;
  const std::optional<TimedPose> odom = odometry_continuity_.correct(odometry, &jumped);
  if (!odom) {
    ++stats_.odometry_rejected;
    warn_once("bad-odometry", "odometry at utime " + std::to_string(odometry.utime) +
                                  " has a NaN, infinite or absurd field and is ignored (the count is in the summary)");
    return;
  }
  if (jumped) {
    ++stats_.odometry_jumps;
    warn_once("odometry-jump", "odometry at utime " + std::to_string(odometry.utime) + " jumped " +
                                   std::to_string(odometry_continuity_.last_jump_m()) + " m / " +
                                   std::to_string(odometry_continuity_.last_jump_rad()) +
                                   " rad since the previous message, more than the robot can move: taken as an "
                                   "odometry reset, not as motion (further jumps are counted in the summary)");
  }
  if (!odometry_.add(*odom)) {
    ++stats_.odometry_out_of_order;
    return;
  }
  // A scan waits for the odometry to pass its end: this message may be the one (live, the pose then goes
  // out now rather than at the next scan).
  if (params_.mode != SlamMode::kMappingOnly && !pending_.empty()) process_ready(event_utime, false);
}

void SlamSystem::finish(int64_t event_utime) {
  process_ready(event_utime, true);
  if (estimator_->finish()) map_dirty_ = true;
  copy_estimator_stats();
  if (stationary())
    warn_once("stationary", "the robot never moved (its odometry stayed within " +
                                std::to_string(params_.slam_map_min_trans_m) + " m and " +
                                std::to_string(params_.slam_map_min_rot_rad) + " rad of the first scan's): full "
                                "SLAM mapped only what the first scan saw");
  if (map_dirty_) publish_map(last_map_utime_, event_utime);
}

namespace {
// A scan swept in a small part of the scan period (a lidar that sweeps half a turn and pauses): the pose
// stream's difference across so short a span is mostly its own stamp jitter (messages stamped on arrival,
// in bursts; scans too), not motion, and reading it at the sweep's end jumps past poses that arrived after
// the scan. The scan is placed at the pose of its own stamp, and its motion within the sweep is the pose
// stream's mean velocity over the last scan period (PR 5.4: odometry as a relative motion between two
// well-separated times). Back-to-back scans (a rotating lidar) keep the poses at their own start and end.
bool short_sweep_poses(const LaserScan& scan, const PoseBuffer& poses, double period_s, Pose2D* start,
                       Pose2D* end) {
  const int64_t t0 = scan.start_utime(), t1 = scan.end_utime();
  const double span = static_cast<double>(t1 - t0), period = 1e6 * period_s;
  if (!(span > 0.0) || !(2.0 * span < period)) return false;
  const auto at_stamp = poses.at(scan.utime);
  const auto before = poses.at(scan.utime - static_cast<int64_t>(period));
  if (!at_stamp || !before) return false;
  const Pose2D motion = relative(*before, *at_stamp);  // over one period, ending at the stamp
  auto advanced = [&](int64_t t) {
    return compose(*at_stamp, interpolate(Pose2D{}, motion, static_cast<double>(t - scan.utime) / period));
  };
  *start = advanced(t0);
  *end = advanced(t1);
  return true;
}
}  // namespace

void SlamSystem::process_ready(int64_t event_utime, bool at_end) {
  // Mapping-only places scans by the pose input; localization and SLAM by odometry (the action model).
  const bool by_odometry = params_.mode != SlamMode::kMappingOnly;
  const PoseBuffer& poses = by_odometry ? odometry_ : poses_;
  while (!pending_.empty()) {
    const LaserScan& s = pending_.front();
    if (poses.empty() && !at_end) return;
    // Wait until the pose stream has passed the end of the scan (the end pose is interpolated, not guessed).
    if (!at_end && poses.back().utime < s.end_utime()) return;
    auto start = poses.at(s.start_utime());
    auto end = poses.at(s.end_utime());
    // Scans stamped in bursts measure periods far shorter than the lidar's: the nominal one is a floor.
    const double period_s = std::max(stats_.last_scan_period_s, params_.scan_import.scan_period_s);
    const bool short_sweep = start && end && short_sweep_poses(s, poses, period_s, &*start, &*end);
    if (start && end) {
      if (params_.deskew_turn_rate_changes && !short_sweep) {
        deskew_heading_changes(s, poses, *start, *end, &deskewed_);
        process_scan(deskewed_, *start, *end, event_utime);
      } else {
        process_scan(s, *start, *end, event_utime);
      }
    } else {
      ++stats_.scans_without_pose;
      warn_once("no-pose", "a scan at utime " + std::to_string(s.utime) + " has no " +
                               (by_odometry ? "odometry" : "pose") +
                               " within the tolerance of its time; such scans are dropped "
                               "(does the " + (by_odometry ? "odometry" : "pose") +
                               " channel carry poses on the lidar's clock?)");
    }
    pending_.pop_front();
  }
}

void SlamSystem::deskew_heading_changes(const LaserScan& scan, const PoseBuffer& poses, const Pose2D& start,
                                        const Pose2D& end, LaserScan* out) {
  // The moving laser scan places beam i at the pose interpolated linearly in time between the scan's start
  // and end poses: a constant turn rate. A controller that speeds a turn in place up or down within a scan
  // leaves the heading off that line mid-scan, which skews the scan (and full SLAM bakes it into the map).
  // The pose stream (odometry, faster than the scans) knows the heading at each beam's time: its
  // deviation from the line is folded into the beam's angle (the beam points along pose.theta - theta).
  // Position deviations from the line are small at the robot's accelerations and are left to the interpolation.
  *out = scan;
  const int64_t t0 = scan.start_utime(), t1 = scan.end_utime();
  if (t1 <= t0) return;
  const double span = static_cast<double>(t1 - t0);
  const double turn = angle_diff(end.theta, start.theta);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const auto p = poses.at(scan.times[i]);
    if (!p) continue;
    const double alpha = static_cast<double>(scan.times[i] - t0) / span;
    const double dev = angle_diff(p->theta, start.theta + alpha * turn);
    out->thetas[i] = static_cast<float>(scan.thetas[i] - dev);
  }
}

void SlamSystem::process_scan(const LaserScan& scan, const Pose2D& start, const Pose2D& end, int64_t event_utime) {
  // Mapping-only: start and end are the given poses. Localization and full SLAM: they are odometry,
  // and the estimator's pose replaces the end pose.
  const EstimatorStep step = estimator_->add_scan(scan, start, end);
  count_step(scan, end, step);
  if (step.map_changed) map_dirty_ = true;
  if (params_.mode != SlamMode::kMappingOnly) trajectory_.push_back({scan.end_utime(), step.pose});
  if (params_.mode == SlamMode::kFullSlam) {
    if (stats_.scans_processed == 0) first_odom_end_ = end;
    const Pose2D d = relative(first_odom_end_, end);
    stats_.robot_moved = stats_.robot_moved || std::hypot(d.x, d.y) >= params_.slam_map_min_trans_m ||
                         std::fabs(d.theta) >= params_.slam_map_min_rot_rad;
  }
  if (stats_.scans_processed == 0) stats_.first_scan_utime = scan.utime;
  stats_.last_scan_utime = scan.utime;
  ++stats_.scans_processed;
  if (map_dirty_) last_map_utime_ = scan.utime;
  publish(scan, step.pose, event_utime);
}

void SlamSystem::count_step(const LaserScan& scan, const Pose2D& end, const EstimatorStep& step) {
  if (step.quality) count_filter_quality(scan, *step.quality);
  if (params_.mode != SlamMode::kMappingOnly) check_odometry(scan, end, step.estimate);
  count_mapping(step.mapping);
  if (step.map_changed) ++stats_.scans_mapped;
  copy_estimator_stats();
}

void SlamSystem::count_filter_quality(const LaserScan& scan, const FilterQuality& q) {
  if (!q.updated) return;
  if (stats_.filter_updates == 0 || q.effective_sample_size < stats_.min_effective_sample_size)
    stats_.min_effective_sample_size = q.effective_sample_size;
  ++stats_.filter_updates;
  stats_.sum_log_likelihood_per_beam += q.best_log_likelihood_per_beam;
  stats_.resamples += q.resampled ? 1 : 0;
  stats_.injected += q.injected;
  if (q.lost) {
    ++stats_.scans_lost;
    warn_once("lost", "the scan at utime " + std::to_string(scan.utime) +
                          " fits the map poorly (best mean log-likelihood per beam " +
                          std::to_string(q.best_log_likelihood_per_beam) +
                          "): localization may be lost (the count is in the summary)");
  }
}

void SlamSystem::copy_estimator_stats() {
  const EstimatorStats& e = estimator_->stats();
  stats_.ml_rejected = e.ml_rejected;
  stats_.beams_unmapped = e.beams_unmapped;
  stats_.ml_degenerate = e.ml_degenerate;
  stats_.scan_steps = e.scan_steps;
  stats_.graph_nodes = e.graph_nodes;
  stats_.loop_attempts = e.loop_attempts;
  stats_.loop_closures = e.loop_closures;
  stats_.optimizations = e.optimizations;
  stats_.local_matches_rejected = e.local_matches_rejected;
  stats_.max_correction_m = e.max_correction_m;
}

void SlamSystem::count_mapping(const MappingStats& ms) {
  stats_.hits_outside_map += ms.hits_outside;
  stats_.beams_from_outside += ms.origins_outside;
  if (ms.grew) ++stats_.map_growths;
  if (ms.growth_refused)
    warn_once("growth-refused", "the map would grow beyond " + std::to_string(params_.map_max_cells) +
                                    " cells (or a pose is not finite); it is clipped there (the count of clipped "
                                    "end points is in the summary)");
  else if (ms.hits_outside > 0)
    warn_once("clip", "beam end points fall outside the map, which is clipped (not grown); use a larger map "
                      "size, or no fixed size so that it grows, to keep them (the count is in the summary)");
}

void SlamSystem::check_odometry(const LaserScan& scan, const Pose2D& odometry_end, const Pose2D& estimate) {
  if (have_check_) {
    odometry_check_.add(relative(check_odometry_, odometry_end), relative(check_estimate_, estimate), scan);
    stats_.odometry_disagreements = odometry_check_.disagreements();
    stats_.odometry_frozen_scans = odometry_check_.frozen_scans();
  }
  check_odometry_ = odometry_end, check_estimate_ = estimate, have_check_ = true;
  if (stats_.odometry_frozen_scans > 0)
    warn_once("odometry-frozen", "the odometry stood still while the scans showed the robot moving (from utime " +
                                     std::to_string(scan.utime) + "): frozen odometry? the estimate cannot follow "
                                     "the robot without it (the count is in the summary)");
  // A stretch now and then is corrected hard (a wheel slips); odometry that lies does it on many.
  constexpr int64_t kMinDisagreements = 10;
  constexpr double kShare = 0.3;
  const int64_t n = odometry_check_.stretches();
  if (stats_.odometry_disagreements >= kMinDisagreements &&
      static_cast<double>(stats_.odometry_disagreements) > kShare * static_cast<double>(n))
    warn_once("odometry-disagrees", "the scans contradict the odometry on " +
                                        std::to_string(stats_.odometry_disagreements) + " of " + std::to_string(n) +
                                        " stretches of travel (a wrong odometry calibration, slip?): the estimate "
                                        "follows the scans (the count is in the summary)");
}

void SlamSystem::publish(const LaserScan& scan, const Pose2D& pose, int64_t event_utime) {
  if (params_.publish_pose && out_.pose) out_.pose({scan.utime, pose}, event_utime);
  const std::vector<Particle>* particles = estimator_->particles();
  if (particles && params_.particles_every_n_scans > 0 && stats_.scans_processed % params_.particles_every_n_scans == 0) {
    ++stats_.particles_published;
    if (out_.particles) out_.particles(*particles, scan.utime, event_utime);
  }
  const bool fixed_map = params_.mode == SlamMode::kLocalizationOnly;
  if (map_dirty_ && (fixed_map || (params_.map_every_n_scans > 0 &&
                                   stats_.scans_processed % params_.map_every_n_scans == 0))) {
    if (fixed_map || map_within_budget()) publish_map(scan.utime, event_utime);
    else ++stats_.maps_deferred;
  }
}

bool SlamSystem::map_within_budget() const {
  if (params_.map_publish_cells_per_scan <= 0 || !map_published_) return true;
  const int64_t cells = static_cast<int64_t>(map().num_cells());
  const int64_t gap = (cells + params_.map_publish_cells_per_scan - 1) / params_.map_publish_cells_per_scan;
  return stats_.scans_processed - last_map_publish_scan_ >= gap;
}

void SlamSystem::publish_map(int64_t utime, int64_t event_utime) {
  map_dirty_ = false;
  map_published_ = true;
  last_map_publish_scan_ = stats_.scans_processed;
  ++stats_.maps_published;
  if (out_.map) out_.map(map(), utime, event_utime);
}

}  // namespace botlab
