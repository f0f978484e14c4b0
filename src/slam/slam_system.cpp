#include "slam/slam_system.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "slam/occupancy_grid_msg.hpp"

namespace botlab {

ParamSchema slam_param_schema(SlamParams* p) {
  ParamSchema s;
  s.add_all("mapping", mapping_param_schema(&p->mapping));
  s.add_all("filter", particle_filter_param_schema(&p->pf));
  s.add("scan.max_range_m", &p->scan_import.max_range_m, "longer lidar ranges are no returns, m", positive())
      .add("map.every_n_scans", &p->map_every_n_scans, "publish SLAM_MAP every n-th scan (0: only at the end)",
           non_negative())
      .add("map.block_m", &p->map_block_m, "a growing map grows by whole blocks of this size, m", positive())
      .add("map.publish_cells_per_scan", &p->map_publish_cells_per_scan,
           "a map of N cells is published at most every ceil(N / this) scans (0: no budget)", non_negative())
      .add("particles_every_n_scans", &p->particles_every_n_scans,
           "publish SLAM_PARTICLES every n-th scan (0: never)", non_negative())
      .add("slam.map_min_trans_m", &p->slam_map_min_trans_m, "full SLAM maps a scan after this much motion, m",
           non_negative())
      .add("slam.map_min_rot_rad", &p->slam_map_min_rot_rad, "... or this much rotation, rad", non_negative())
      .add("loop.enabled", &p->slam_loop_closure, "pose graph with loop closures; the map is rebuilt at the "
           "optimised poses")
      .add("loop.live_correction", &p->slam_loop_live_correction,
           "optimisations move the filter and rebuild the map (else only trajectory_optimized.tum)")
      .add("loop.loosen_snaps", &p->slam_loop_loosen_snaps,
           "filter edges as loose as their disagreement with odometry")
      .add("loop.beam_stride", &p->slam_loop_beam_stride, "matching points: every n-th beam", between(1, 1000))
      .add("loop.edge_sigma_m", &p->slam_loop_match_sigma_xy_m, "consecutive-edge standard deviation, m",
           positive())
      .add("loop.edge_sigma_rad", &p->slam_loop_match_sigma_theta_rad, "consecutive-edge standard deviation, rad",
           positive())
      .add("loop.submap_nodes", &p->slam_loop.submap_nodes, "nodes per submap", between(1, 100000))
      .add("loop.submap_cell_m", &p->slam_loop.submap_grid.meters_per_cell, "submap grid cell, m", positive())
      .add("loop.submap_sigma_m", &p->slam_loop.submap_grid.sigma_m, "submap likelihood width, m", positive())
      .add("loop.sigma_m", &p->slam_loop.loop_sigma_xy_m, "loop-edge standard deviation, m", positive())
      .add("loop.sigma_rad", &p->slam_loop.loop_sigma_theta_rad, "loop-edge standard deviation, rad", positive())
      .add("loop.min_score", &p->slam_loop.loop_min_score, "loop matches are accepted above this score")
      .add("loop.min_slide_drop", &p->slam_loop.loop_min_slide_drop,
           "reject loop matches whose score drops less than this a little off (a corridor)", non_negative())
      .add("loop.window_m", &p->slam_loop.loop_match.window_xy_m, "loop search window, +- m", positive());
  s.add_all("graph", graph_slam_param_schema(&p->graph));  // the scan-matching front end
  return s;
}

const char* slam_mode_name(SlamMode mode) {
  switch (mode) {
    case SlamMode::kMappingOnly: return "mapping-only";
    case SlamMode::kLocalizationOnly: return "localization-only";
    case SlamMode::kFullSlam: return "full SLAM";
  }
  return "?";
}

const char* slam_front_end_name(SlamFrontEnd f) {
  switch (f) {
    case SlamFrontEnd::kFilter: return "filter";
    case SlamFrontEnd::kScanMatch: return "scan_match";
  }
  return "?";
}

namespace {
// Full SLAM keeps the fixed particle count and single-Gaussian motion noise its defaults were chosen with:
// KLD sampling and the wide motion samples are for localization on a fixed map (not evaluated on a map
// being built from the estimates).
ParticleFilterParams filter_params_for(const SlamParams& p) {
  ParticleFilterParams f = p.pf;
  if (p.mode == SlamMode::kFullSlam) {
    f.kld.enabled = false;
    f.action.wide_fraction = 0.0;
  }
  return f;
}

// The mapper of a mode: a growing map grows in mapping-only and full SLAM (localization maps nothing).
MappingParams mapping_params_for(const SlamParams& p) {
  MappingParams m = p.mapping;
  const bool grows = p.map_grows && p.mode != SlamMode::kLocalizationOnly;
  m.grow_block_m = grows ? p.map_block_m : 0.0;
  m.max_grid_cells = p.map_max_cells;
  return m;
}

// A growing map's start: the lattice blocks covering a block-sized square centred on the pose.
OccupancyGrid start_map_around(const Pose2D& pose, const SlamParams& p) {
  GridGeometry g;
  g.meters_per_cell = p.map_geometry.meters_per_cell;
  OccupancyGrid m(g);
  const int block = std::max(1, static_cast<int>(std::lround(p.map_block_m / g.meters_per_cell)));
  const double h = 0.5 * p.map_block_m;
  if (!m.grow_to_include(pose.x - h, pose.y - h, pose.x + h, pose.y + h, block, p.map_max_cells))
    m.grow_to_include(-h, -h, h, h, block, p.map_max_cells);  // a pose too far out: start at the origin
  return m;
}

bool has_returns(const LaserScan& scan) {
  return std::any_of(scan.ranges.begin(), scan.ranges.end(), [](float r) { return r > 0.0f; });
}

PoseBufferParams pose_buffer_params(const SlamParams& p) {
  PoseBufferParams b;
  b.capacity = p.pose_buffer_capacity;
  b.max_extrapolation_us = p.pose_tolerance_us;
  return b;
}
}  // namespace

SlamSystem::SlamSystem(const SlamParams& params, SlamOutputs outputs)
    : params_(params),
      out_(std::move(outputs)),
      mapper_(mapping_params_for(params)),
      poses_(pose_buffer_params(params)),
      odometry_(pose_buffer_params(params)),
      odometry_continuity_(params.odometry_continuity),
      lidar_clock_(params.stream_clock),
      odometry_clock_(params.stream_clock),
      pose_clock_(params.stream_clock),
      filter_(filter_params_for(params)),
      loop_(params.slam_loop) {
  if (params_.mode == SlamMode::kLocalizationOnly) {
    if (params_.localization_map.geometry().num_cells() == 0)
      throw std::invalid_argument("localization-only needs a map (localization_map is empty)");
    params_.map_geometry = params_.localization_map.geometry();
    params_.map_grows = false;  // the map file as given
  }
  if (params_.pf.num_particles <= 0)
    throw std::invalid_argument("the particle count must be positive (got " + std::to_string(params_.pf.num_particles) + ")");
  const GridGeometry& g = params_.map_geometry;
  if (params_.map_grows) {
    if (!(g.meters_per_cell > 0.0) || !std::isfinite(g.meters_per_cell) || !std::isfinite(params_.map_block_m) ||
        params_.map_block_m < g.meters_per_cell || params_.map_max_cells == 0)
      throw std::invalid_argument("a growing map needs a positive cell size and a block of at least one cell (cell " +
                                  std::to_string(g.meters_per_cell) + " m, block " +
                                  std::to_string(params_.map_block_m) + " m)");
  } else if (g.width <= 0 || g.height <= 0 || !(g.meters_per_cell > 0.0))
    throw std::invalid_argument("map size must be positive (width " + std::to_string(g.width) + ", height " +
                                std::to_string(g.height) + ", cell " + std::to_string(g.meters_per_cell) + " m)");
  if (params_.mapping.hit_odds < 0 || params_.mapping.miss_odds < 0 || params_.mapping.hit_odds > 127 ||
      params_.mapping.miss_odds > 127)
    throw std::invalid_argument("hit and miss odds must lie in [0, 127]");
  if (!(params_.mapping.max_range_m > 0.0f)) throw std::invalid_argument("max range must be positive");
  map_ = params_.map_grows ? start_map_around(params_.initial_pose, params_) : OccupancyGrid(g);
  if (params_.mode == SlamMode::kLocalizationOnly) {
    map_ = params_.localization_map;
    params_.localization_map = OccupancyGrid();  // one copy is enough
    filter_.set_map(map_);
    if (!filter_.sensor_model().map_has_obstacles())
      throw std::invalid_argument("the localization map has no occupied cell to localize against");
    if (params_.global_init) {
      if (!filter_.initialize_global()) throw std::invalid_argument("the localization map has no free cell");
    } else {
      filter_.initialize_at(params_.initial_pose);
    }
    map_dirty_ = true;  // the fixed map is published once (at the first scan, or at finish)
  } else if (params_.mode == SlamMode::kFullSlam) {
    // The first pose defines the map frame: every particle starts exactly there.
    filter_.initialize_at(params_.initial_pose);
    for (std::size_t i = 0; i < filter_.particles().size(); ++i) filter_.set_particle_pose(i, params_.initial_pose);
    if (params_.front_end == SlamFrontEnd::kScanMatch)
      scan_match_ = std::make_unique<ScanMatchSlam>(params_.graph, mapping_params_for(params_), params_.initial_pose);
  }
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

bool SlamSystem::accept_scan_stamp(const lidar_t& msg, int64_t event_utime) {
  const StampVerdict v = lidar_clock_.check(msg.utime, event_utime);
  if (v == StampVerdict::kOutlier) {
    ++stats_.scans_stamp_outliers;
    warn_once("scan-stamp", "lidar scan at utime " + std::to_string(msg.utime) +
                                " is far from the scan stream's recent stamps; skipped (further ones are "
                                "counted in the summary)");
    return false;
  }
  if (v == StampVerdict::kRestart) {
    have_scan_ = false;
    have_accepted_scan_ = false;
    on_stream_restart("lidar", msg.utime);
  }
  return true;
}

void SlamSystem::on_lidar_dropped(const lidar_t& msg, int64_t event_utime) {
  ++stats_.scans_received;
  ++stats_.scans_dropped_busy;
  if (!accept_scan_stamp(msg, event_utime)) return;
  last_scan_msg_utime_ = msg.utime;
  have_scan_ = true;
}

void SlamSystem::on_lidar(const lidar_t& msg, int64_t event_utime) {
  ++stats_.scans_received;
  if (!accept_scan_stamp(msg, event_utime)) return;
  ScanImportParams ip = params_.scan_import;
  if (params_.measure_scan_period && have_scan_) {
    // In doubles: absurd stamps (a corrupt message) would overflow the int64 difference.
    const double dt = (static_cast<double>(msg.utime) - static_cast<double>(last_scan_msg_utime_)) * 1e-6;
    if (dt >= params_.min_measured_period_s && dt <= params_.max_measured_period_s) ip.scan_period_s = dt;
  }
  last_scan_msg_utime_ = msg.utime;
  have_scan_ = true;
  LaserScan scan;
  std::string error;
  if (!scan_from_msg(msg, ip, &scan, &error)) {
    ++stats_.scans_rejected;
    warn_once("bad-scan", "lidar scan at utime " + std::to_string(msg.utime) + " skipped: " + error +
                              " (further bad scans are counted in the summary)");
    return;
  }
  if (have_accepted_scan_ && msg.utime <= last_accepted_scan_utime_) {
    // Time went backwards (a replayed or restarted source): the filter must not move back along the odometry.
    ++stats_.scans_out_of_order;
    warn_once("scan-order", "lidar scan at utime " + std::to_string(msg.utime) +
                                " is not after the previous scan (time went backwards); skipped (further "
                                "ones are counted in the summary)");
    return;
  }
  last_accepted_scan_utime_ = msg.utime;
  have_accepted_scan_ = true;
  stats_.last_scan_period_s = ip.scan_period_s;
  if (!has_returns(scan)) {
    // Processed all the same (localization follows odometry through it), but neither weighted nor mapped.
    ++stats_.scans_without_returns;
    warn_once("no-returns", "lidar scan at utime " + std::to_string(msg.utime) +
                                " has no valid beam (all NaN, zero or out of range): the pose follows "
                                "odometry until scans return (the count is in the summary)");
  }
  pending_.push_back(std::move(scan));
  while (pending_.size() > params_.max_pending_scans) {
    pending_.pop_front();
    ++stats_.scans_overflowed;
    warn_once("overflow", "scans are arriving without poses to place them; the oldest are dropped");
  }
  process_ready(event_utime, false);
}

void SlamSystem::on_pose(const pose_xyt_t& msg, int64_t event_utime) {
  ++stats_.poses_received;
  if (params_.mode != SlamMode::kMappingOnly) return;  // the estimators make their own poses
  const StampVerdict v = pose_clock_.check(msg.utime, event_utime);
  if (v == StampVerdict::kOutlier) {
    ++stats_.poses_stamp_outliers;
    warn_once("pose-stamp", "pose at utime " + std::to_string(msg.utime) +
                                " is far from the pose stream's recent stamps; ignored (further ones are counted)");
    return;
  }
  if (v == StampVerdict::kRestart) {
    poses_.clear();
    on_stream_restart("pose", msg.utime);
  }
  if (!poses_.add(timed_pose_from_msg(msg))) {
    ++stats_.poses_out_of_order;
    return;
  }
  process_ready(event_utime, false);
}

void SlamSystem::on_odometry(const odometry_t& msg, int64_t event_utime) {
  ++stats_.odometry_received;
  const StampVerdict v = odometry_clock_.check(msg.utime, event_utime);
  if (v == StampVerdict::kOutlier) {
    ++stats_.odometry_stamp_outliers;
    warn_once("odometry-stamp", "odometry at utime " + std::to_string(msg.utime) +
                                    " is far from the odometry stream's recent stamps; ignored (further ones "
                                    "are counted in the summary)");
    return;
  }
  if (v == StampVerdict::kRestart) {
    // The new stream goes on from the last continuous pose (no motion across the restart).
    odometry_.clear();
    odometry_continuity_.restart();
    on_stream_restart("odometry", msg.utime);
  }
  bool jumped = false;
  const std::optional<TimedPose> odom = odometry_continuity_.correct(timed_pose_from_msg(msg), &jumped);
  if (!odom) {
    ++stats_.odometry_rejected;
    warn_once("bad-odometry", "odometry at utime " + std::to_string(msg.utime) +
                                  " has a NaN, infinite or absurd field and is ignored (the count is in the summary)");
    return;
  }
  if (jumped) {
    ++stats_.odometry_jumps;
    warn_once("odometry-jump", "odometry at utime " + std::to_string(msg.utime) + " jumped " +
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
  if (scan_match_ && scan_match_->finish(&map_)) {
    map_dirty_ = true;
    stats_.optimizations = scan_match_->graph_slam().stats().optimizations;
  }
  if (loop_closure_ran() && loop_.stats().loop_closures > 0) {
    // The closures since the last optimisation are not wasted (and the final map is rebuilt).
    const Pose2D before = loop_.graph().nodes().back();
    corrected_ = false;
    if (loop_.finish()) apply_optimization(before);
    stats_.optimizations = loop_.stats().optimizations;
  }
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

void SlamSystem::map_scan(const LaserScan& scan, const Pose2D& start, const Pose2D& end, const Pose2D& odom_end) {
  const bool graph = loop_closure_ran();
  // A growing map starts around the first mapped pose (mapping-only learns it from its pose input).
  if (params_.map_grows && !have_mapped_) map_ = start_map_around(end, params_);
  MappingStats ms;
  if (graph) {
    // The same as Mapper::update, with the rays kept for rebuilding the map at optimised poses.
    MovingScanParams mp;
    mp.beam_stride = params_.mapping.ray_stride;
    build_moving_scan(scan, start, end, mp, &map_rays_);
    ms = mapper_.update_rays(map_rays_, end, &map_);
  } else {
    ms = mapper_.update(scan, start, end, &map_);
  }
  count_mapping(ms);
  map_dirty_ = true;
  filter_map_stale_ = true;
  last_mapped_pose_ = end;
  have_mapped_ = true;
  ++stats_.scans_mapped;
  if (graph) add_to_graph(map_rays_, end, odom_end);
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

Pose2D SlamSystem::match_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end) {
  MappingStats ms;
  const ScanMatchSlamStep step = scan_match_->add_scan(scan, odom_start, odom_end, &map_, &ms);
  count_mapping(ms);
  if (step.map_changed) {
    map_dirty_ = true;
    have_mapped_ = true;
    ++stats_.scans_mapped;
  }
  const GraphSlamStats& g = scan_match_->graph_slam().stats();
  stats_.graph_nodes = g.nodes;
  stats_.loop_attempts = g.loop_attempts;
  stats_.loop_closures = g.loop_closures;
  stats_.optimizations = g.optimizations;
  stats_.local_matches_rejected = g.local_matches_rejected;
  return step.pose;
}

void SlamSystem::add_to_graph(const std::vector<ScanRay>& rays, const Pose2D& pose, const Pose2D& odom_end) {
  const int n = static_cast<int>(loop_.graph().size());
  bool new_node = n == 0;
  if (!new_node) {
    const Pose2D d = relative(last_node_odom_, odom_end);
    new_node = std::hypot(d.x, d.y) >= params_.slam_node_min_distance_m ||
               std::fabs(d.theta) >= params_.slam_node_min_angle_rad;
  }
  if (new_node) {
    scan_end_points(rays, static_cast<float>(params_.scan_import.min_range_m),
                    static_cast<float>(params_.pf.sensor.max_range_m), params_.slam_loop_beam_stride, &node_points_);
    new_node = n == 0 || node_points_.size() >= 10;  // too few returns to match: not a node
  }
  if (!new_node) {
    const int node = n - 1;
    mapped_scans_.push_back({rays, node, relative(loop_.graph().nodes()[node], pose)});
    return;
  }
  Pose2D z;
  Eigen::Matrix3d info = information_from_sigmas(params_.slam_loop_match_sigma_xy_m, params_.slam_loop_match_sigma_theta_rad);
  if (n > 0) {
    const Pose2D prev = loop_.graph().nodes()[n - 1];
    z = relative(prev, pose);
    if (params_.slam_loop_loosen_snaps) {
      const Pose2D d = relative(relative(last_node_odom_, odom_end), z);
      info = information_from_sigmas(std::max(params_.slam_loop_match_sigma_xy_m, std::hypot(d.x, d.y)),
                                     std::max(params_.slam_loop_match_sigma_theta_rad, std::fabs(d.theta)));
    }
  }
  loop_.add_node(pose, node_points_);
  if (n > 0) loop_.add_edge({n - 1, n, z, info, false});
  last_node_odom_ = odom_end;
  ++stats_.graph_nodes;
  mapped_scans_.push_back({rays, n, Pose2D{}});
  if (loop_.process_newest(true)) apply_optimization(pose);
  stats_.loop_attempts = loop_.stats().loop_attempts;
  stats_.loop_closures = loop_.stats().loop_closures;
  stats_.optimizations = loop_.stats().optimizations;
}

void SlamSystem::apply_optimization(const Pose2D& newest_before) {
  // The newest node's correction, as a transform of the map frame: x_new = t (+) x_old.
  const Pose2D t = compose(loop_.graph().nodes().back(), inverse(newest_before));
  stats_.max_correction_m = std::max(stats_.max_correction_m, distance(loop_.graph().nodes().back(), newest_before));
  if (!params_.slam_loop_live_correction) return;
  filter_.transform_particles(t);
  if (have_ml_estimate_) ml_estimate_ = compose(t, ml_estimate_);
  last_mapped_pose_ = compose(t, last_mapped_pose_);
  pending_correction_ = corrected_ ? compose(t, pending_correction_) : t;
  corrected_ = true;
  // The map again from every mapped scan at its node's optimised pose.
  // A growing map keeps its extent (and grows again if the optimised poses reach further).
  map_ = OccupancyGrid(params_.map_grows ? map_.geometry() : params_.map_geometry);
  const auto& nodes = loop_.graph().nodes();
  for (const MappedScan& m : mapped_scans_) mapper_.update_rays(m.rays, compose(nodes[m.node], m.from_node), &map_);
  filter_.set_map(map_);
  filter_has_map_ = true;
  filter_map_stale_ = false;
  map_dirty_ = true;
}

std::vector<TimedPose> SlamSystem::optimized_trajectory() const {
  if (scan_match_) return scan_match_->optimized_trajectory();
  std::vector<TimedPose> out;
  if (!loop_closure_ran()) return out;
  out.reserve(trajectory_.size());
  const auto& nodes = loop_.graph().nodes();
  for (std::size_t i = 0; i < trajectory_.size(); ++i) {
    const int node = traj_node_[i];
    out.push_back({trajectory_[i].utime, node < 0 ? trajectory_[i].pose : compose(nodes[node], traj_from_node_[i])});
  }
  return out;
}

Pose2D SlamSystem::localize(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end, bool* map_it) {
  const bool slam = params_.mode == SlamMode::kFullSlam;
  *map_it = false;
  if (slam && !have_mapped_) {
    if (!has_returns(scan) || moved_before_map_) {
      // Scans without a return before the first map: nothing to map or weight, the pose follows odometry
      // (the filter's predicted cloud) and the first scan with returns is mapped where that left it.
      moved_before_map_ = true;
      *map_it = has_returns(scan);
      return filter_.update(scan, odom_start, odom_end);
    }
    // The first scan makes the map from the initial pose; its odometry is the filter's reference.
    filter_.predict(odom_end);
    *map_it = true;
    return params_.initial_pose;
  }
  if (slam && filter_map_stale_) {
    // Only the likelihood table near changed obstacle cells is recomputed (cheap per scan).
    if (filter_has_map_) filter_.update_map(map_); else filter_.set_map(map_);
    filter_has_map_ = true;
    filter_map_stale_ = false;
  }
  // Full SLAM: beams that end in unmapped space at the predicted pose are scored as no-returns (the
  // scan is still mapped whole), so they cannot pull the estimate toward poses that put them on walls
  // already mapped (slam_ignore_unmapped_beams).
  const LaserScan& scored = slam && params_.slam_ignore_unmapped_beams ? gate_unmapped_beams(scan, odom_start, odom_end)
                                                                        : scan;
  last_odom_end_ = odom_end;
  Pose2D est = filter_.update(scored, odom_start, odom_end);
  if (slam && params_.slam_ml_estimate) {
    // The filter's estimate (the weighted mean near the best particle) is replaced by the most likely
    // pose of this scan on the map; a scan the filter did not weight keeps the last one, moved by the
    // odometry since (a stationary robot: the same pose; a scan without returns: the
    // pose follows odometry instead of freezing).
    if (filter_.quality().updated) est = most_likely_pose(est);
    else if (have_ml_estimate_) est = compose(ml_estimate_, relative(ml_odom_, odom_end));
    ml_estimate_ = est;
    ml_odom_ = odom_end;
    have_ml_estimate_ = true;
  }
  const FilterQuality& q = filter_.quality();
  if (q.updated) {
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
  if (slam) {
    const Pose2D d = relative(last_mapped_pose_, est);
    *map_it = std::hypot(d.x, d.y) >= params_.slam_map_min_trans_m ||
              std::fabs(d.theta) >= params_.slam_map_min_rot_rad;
  }
  return est;
}

Pose2D SlamSystem::most_likely_pose(const Pose2D& start) {
  // Pattern search (coordinate ascent with halving steps) on the filter's own sensor model, on the scan
  // it has just weighted, untempered. The weighted mean of a tempered cloud is the posterior's mean,
  // which sits off the most likely pose wherever the likelihood is lopsided (a corridor's end, a
  // doorway). Full SLAM maps each scan at its estimate, so such an offset is added to the map scan after
  // scan; the most likely pose is not biased that way. A few dozen likelihood evaluations per scan.
  const SensorModel& sm = filter_.sensor_model();
  Pose2D p = start;
  double best = sm.log_likelihood(p);
  double step_xy = params_.slam_ml_step_xy_m, step_th = params_.slam_ml_step_theta_rad;
  for (int round = 0; round < params_.slam_ml_rounds; ++round) {
    for (int iter = 0; iter < params_.slam_ml_max_moves; ++iter) {
      bool moved = false;
      for (int k = 0; k < 6; ++k) {
        Pose2D q = p;
        const double sign = (k % 2 == 0) ? 1.0 : -1.0;
        if (k < 2) q.x += sign * step_xy;
        else if (k < 4) q.y += sign * step_xy;
        else q.theta = wrap_angle(q.theta + sign * step_th);
        const double l = sm.log_likelihood(q);
        if (l > best) best = l, p = q, moved = true;
      }
      if (!moved) break;
    }
    step_xy *= 0.5;
    step_th *= 0.5;
  }
  // A climb that wandered off the cloud found another basin, not a refinement: keep the filter's.
  if (distance(p, start) > params_.slam_ml_max_shift_m ||
      std::fabs(angle_diff(p.theta, start.theta)) > params_.slam_ml_max_shift_rad) {
    ++stats_.ml_rejected;
    return start;
  }
  filter_.set_particle_pose(filter_.best_index(), p);
  return p;
}

const LaserScan& SlamSystem::gate_unmapped_beams(const LaserScan& scan, const Pose2D& odom_start,
                                                 const Pose2D& odom_end) {
  gated_ = scan;
  if (!have_odom_end_) {
    have_odom_end_ = true;
    return gated_;
  }
  // The estimate this scan will most likely get: the last one moved by the odometry since.
  const Pose2D& last = have_ml_estimate_ ? ml_estimate_ : filter_.estimate();
  const Pose2D predicted = compose(last, relative(last_odom_end_, odom_end));
  build_moving_scan(scan, odom_start, odom_end, MovingScanParams{1}, &rays_);
  const GridGeometry& g = map_.geometry();
  const float max_range = static_cast<float>(params_.pf.sensor.max_range_m);
  const double c = std::cos(predicted.theta), sn = std::sin(predicted.theta);
  for (std::size_t i = 0; i < rays_.size() && i < gated_.size(); ++i) {
    const ScanRay& r = rays_[i];
    if (!r.hit() || r.range > max_range) continue;
    const double ex = r.origin_x + r.range * r.cos_dir, ey = r.origin_y + r.range * r.sin_dir;
    const CellIndex cell = g.world_to_cell(predicted.x + c * ex - sn * ey, predicted.y + sn * ex + c * ey);
    // Mapped: the end cell is known, or touches an occupied cell (a wall's unseen inside is unknown).
    bool mapped = g.contains(cell) && map_(cell.x, cell.y) != 0;
    for (int k = 0; k < 4 && !mapped; ++k) {
      const int nx = cell.x + (k == 0) - (k == 1), ny = cell.y + (k == 2) - (k == 3);
      mapped = g.contains(nx, ny) && map_(nx, ny) > 0;
    }
    if (!mapped) {
      gated_.ranges[i] = 0.0f;  // no return: the same constant for every particle
      ++stats_.beams_unmapped;
    }
  }
  return gated_;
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

void SlamSystem::process_scan(const LaserScan& scan, const Pose2D& start, const Pose2D& end, int64_t event_utime) {
  // Mapping-only: start and end are the given poses. Localization and full SLAM: they are odometry,
  // and the estimate replaces the end pose; the start pose keeps odometry's motion within the scan
  // (the moving laser scan), applied to the estimate.
  Pose2D s_pose = start, e_pose = end;
  bool map_it = true;
  const bool estimated = params_.mode != SlamMode::kMappingOnly;
  if (scan_match_) {
    e_pose = match_scan(scan, start, end);
    map_it = false;
  } else if (estimated) {
    e_pose = localize(scan, start, end, &map_it);
    s_pose = compose(e_pose, relative(end, start));
  }
  if (estimated) check_odometry(scan, end, e_pose);
  corrected_ = false;
  if (map_it && has_returns(scan)) map_scan(scan, s_pose, e_pose, end);
  if (corrected_) e_pose = compose(pending_correction_, e_pose);  // a loop closure moved the map frame
  if (estimated) {
    trajectory_.push_back({scan.end_utime(), e_pose});
    if (loop_closure_ran() && !scan_match_) {
      const int node = static_cast<int>(loop_.graph().size()) - 1;
      traj_node_.push_back(node);
      traj_from_node_.push_back(node < 0 ? Pose2D{} : relative(loop_.graph().nodes()[node], e_pose));
    }
  }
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
  if (params_.publish_pose && out_.pose) out_.pose(pose_to_msg({scan.utime, e_pose}), event_utime);
  if (estimated && !scan_match_ && params_.particles_every_n_scans > 0 &&
      stats_.scans_processed % params_.particles_every_n_scans == 0)
    publish_particles(scan.utime, event_utime);
  const bool fixed_map = params_.mode == SlamMode::kLocalizationOnly;
  if (map_dirty_ && (fixed_map || (params_.map_every_n_scans > 0 &&
                                   stats_.scans_processed % params_.map_every_n_scans == 0))) {
    if (fixed_map || map_within_budget()) publish_map(scan.utime, event_utime);
    else ++stats_.maps_deferred;
  }
}

void SlamSystem::publish_particles(int64_t utime, int64_t event_utime) {
  ++stats_.particles_published;
  if (!out_.particles) return;
  particles_t msg;
  msg.utime = utime;
  const auto& ps = filter_.particles();
  msg.num_particles = static_cast<int32_t>(ps.size());
  msg.particles.resize(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    msg.particles[i].pose = pose_to_msg({utime, ps[i].pose});
    msg.particles[i].parent_pose = pose_to_msg({utime, ps[i].parent_pose});
    msg.particles[i].weight = ps[i].weight;
  }
  out_.particles(msg, event_utime);
}

bool SlamSystem::map_within_budget() const {
  if (params_.map_publish_cells_per_scan <= 0 || !map_published_) return true;
  const int64_t cells = static_cast<int64_t>(map_.num_cells());
  const int64_t gap = (cells + params_.map_publish_cells_per_scan - 1) / params_.map_publish_cells_per_scan;
  return stats_.scans_processed - last_map_publish_scan_ >= gap;
}

void SlamSystem::publish_map(int64_t utime, int64_t event_utime) {
  map_dirty_ = false;
  map_published_ = true;
  last_map_publish_scan_ = stats_.scans_processed;
  ++stats_.maps_published;
  if (out_.map) out_.map(grid_to_msg(map_, utime), event_utime);
}

}  // namespace botlab
