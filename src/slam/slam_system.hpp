#pragma once
// The SLAM orchestration: one object that takes the input messages (LIDAR, the pose channel,
// ODOMETRY), decides when a scan can be processed, runs the estimator of its mode and emits the
// outputs (SLAM_POSE with the scan's utime, SLAM_MAP, SLAM_PARTICLES). It never touches an LCM
// connection, a file or a clock: the offline adapter (slam_offline.hpp) feeds it from a log file, the
// live adapter (lcm_slam_node.hpp) from LCM subscriptions, so both run exactly the same code.
// Every input carries `event_utime`, the log (or receive) time of the message; every output is
// emitted with the event time of the input that triggered it, so a recorded output log lines up with
// the input log.
//
// Modes:
//  - mapping-only (botlab's --mapping-only): the poses come from a pose channel (SLAM_POSE or
//    TRUE_POSE) and only the map is estimated;
//  - localization-only: Monte Carlo localization (slam/particle_filter.hpp) on a fixed map, driven by
//    ODOMETRY (the action model) and LIDAR (the sensor model);
//  - full SLAM: the same filter on the map being built. The robot starts at initial_pose; the first
//    scan makes the initial map; every later scan is localized on the current map first and then
//    added to it from the estimate (the start pose of its moving-scan correction carried over from
//    the odometry), once the robot has moved far enough since the last mapped scan.
// In localization and full SLAM a scan is processed once ODOMETRY has passed its end time.
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/particles_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/param_schema.hpp"
#include "common/lcm_convert.hpp"
#include "common/odometry_continuity.hpp"
#include "common/pose_buffer.hpp"
#include "common/stream_clock.hpp"
#include "slam/loop_closer.hpp"
#include "slam/mapping.hpp"
#include "slam/occupancy_grid.hpp"
#include "slam/odometry_check.hpp"
#include "slam/particle_filter.hpp"
#include "slam/scan_match_slam.hpp"
#include "slam/scan_matcher.hpp"

namespace botlab {

enum class SlamMode { kMappingOnly, kLocalizationOnly, kFullSlam };
const char* slam_mode_name(SlamMode mode);

// Full SLAM's front end: the particle filter on the map being built (botlab's), or graph SLAM's scan
// matching against a rolling local map with its own pose graph and loop closer (slam/scan_match_slam.hpp),
// which holds where odometry is poor and the steps between scans are large.
enum class SlamFrontEnd { kFilter, kScanMatch };
const char* slam_front_end_name(SlamFrontEnd f);

// Full SLAM's loop closer: LoopCloserParams' defaults (graph SLAM's) with smaller submaps, a narrower search,
// loop edges from the nearest node, and sliding matches rejected.
inline LoopCloserParams full_slam_loop_defaults() {
  LoopCloserParams p;
  p.submap_nodes = 20;
  p.loop_match.window_xy_m = 0.5;
  p.loop_match.window_theta_rad = 0.1745;
  p.loop_search_radius_m = 3.0;
  p.link_nearest_node = true;
  p.loop_min_slide_drop = 0.1;
  return p;
}

struct SlamParams {
  SlamMode mode = SlamMode::kMappingOnly;
  MappingParams mapping;
  ScanImportParams scan_import;
  // Scans stamped at once get their beam times spread over the measured interval between consecutive
  // scans (real robots differ: 5 Hz, 13 Hz) when it lies in [min, max]; otherwise over
  // scan_import.scan_period_s. False: always scan_import.scan_period_s.
  bool measure_scan_period = true;
  double min_measured_period_s = 0.02;
  double max_measured_period_s = 0.5;
  // The map grows as the robot goes (mapping-only and full SLAM): it starts as the map_block_m blocks
  // around the first pose (botlab's 10 m x 10 m for a start at the origin) and grows by whole blocks,
  // on a lattice of map_block_m anchored at the world origin, whenever a scan reaches past its edge
  // (slam/mapping.hpp, MappingParams::grow_block_m), up to map_max_cells. map_grows false: the fixed
  // map_geometry (botlab's 10 m x 10 m centred on the origin), clipped at its edge (beams leaving it are
  // counted in SlamStats and reported once). map_geometry.meters_per_cell is the cell size either way.
  // Localization-only uses its map as given.
  bool map_grows = true;
  double map_block_m = 5.0;
  std::size_t map_max_cells = 64000000;
  GridGeometry map_geometry{-5.0, -5.0, 0.05, 200, 200};
  int map_every_n_scans = 1;  // publish SLAM_MAP after every n-th scan (0: only at finish())
  // SLAM_MAP's size budget: a map of N cells is published at most once every ceil(N / budget) scans (and
  // map_every_n_scans), so a map of up to budget cells goes out with every scan and a 100 m x 100 m map
  // (4 million cells at 5 cm, 4 MB) every 20th (2 s at 10 Hz): at most ~budget bytes per scan on LCM.
  // 0: no budget.
  int64_t map_publish_cells_per_scan = 200000;
  bool publish_pose = true;   // emit the pose used for each scan (off when it would echo its own input)
  // A scan is processed once the pose buffer reaches its end time. At its start, and at finish() for
  // the last scans, poses within this margin are extrapolated (clamped); beyond it the scan is dropped.
  int64_t pose_tolerance_us = 250000;
  std::size_t max_pending_scans = 100;  // scans waiting for poses beyond this are dropped, oldest first
  std::size_t pose_buffer_capacity = 20000;
  // The moving laser scan interpolates each beam's pose at a constant rate between the scan's start and
  // end poses; with this on, the heading at each beam's time is taken from the pose stream (odometry, or
  // the pose input of mapping-only) instead, so a turn rate that changes within a scan does not skew it
  // (full SLAM would bake that skew into the map after every turn in place).
  bool deskew_turn_rate_changes = true;
  // ODOMETRY that jumps further between two messages than the robot can move (a driver restart that
  // zeroes it, a reset) is taken as a reset of its frame, not as motion: the step becomes no motion and
  // the stream stays continuous, so the particles are not teleported (common/odometry_continuity.hpp).
  OdometryContinuityParams odometry_continuity;
  // Each input stream's stamps are checked against its recent stamps and the event times they arrived
  // at (common/stream_clock.hpp): a stamp far off is an outlier (counted, never the reference later
  // messages are ordered by); a stream that restarts elsewhere in time is followed after a confirmation.
  StreamClockParams stream_clock;

  // Localization and full SLAM: the particle filter and where it starts.
  ParticleFilterParams pf;
  SlamFrontEnd front_end = SlamFrontEnd::kFilter;
  GraphSlamParams graph;     // full SLAM with the scan-matching front end
  Pose2D initial_pose;       // full SLAM and localization (unless global_init)
  bool global_init = false;  // localization: particles over the map's free space (--global)
  // Localization-only: the fixed map (its geometry replaces map_geometry).
  OccupancyGrid localization_map;
  // Full SLAM: a scan is added to the map only when the estimate moved this far since the last mapped
  // scan (either threshold). Mapping a stationary robot's scans again adds no information but lets
  // one scan's errors saturate the cells.
  double slam_map_min_trans_m = 0.02;
  double slam_map_min_rot_rad = 0.02;
  int particles_every_n_scans = 1;  // publish SLAM_PARTICLES after every n-th scan (0: never)
  // Full SLAM: a beam whose end point, at the predicted pose, falls in unmapped space (an unknown cell
  // with no occupied neighbour) is scored as a no-return. The likelihood field counts unknown space as
  // far from walls, so such beams (new territory ahead) reward any pose that swings them onto walls
  // already mapped; a few of them outweigh the small misfit of all the others, and that pull turns the
  // map a little with every scan while driving into new corridors.
  bool slam_ignore_unmapped_beams = true;
  // Full SLAM: the estimate (what is published and mapped) is the most likely pose of the scan on the map,
  // found by a pattern search on the filter's sensor model from the filter's estimate: steps of
  // slam_ml_step_* halved slam_ml_rounds times (2 cm / 0.01 rad down to 0.6 mm / 0.3 mrad), at most
  // slam_ml_max_moves moves per step size. A climb ending further than slam_ml_max_shift_* from the
  // filter's estimate is discarded. The weighted mean of the particles is biased where the likelihood is
  // lopsided, and full SLAM adds that bias to the map scan after scan (SlamSystem::most_likely_pose).
  bool slam_ml_estimate = true;
  double slam_ml_step_xy_m = 0.02;
  double slam_ml_step_theta_rad = 0.01;
  int slam_ml_rounds = 6;
  int slam_ml_max_moves = 8;
  double slam_ml_max_shift_m = 0.1;
  double slam_ml_max_shift_rad = 0.1;

  // Full SLAM loop closure (slam/loop_closer.hpp, the back end graph SLAM uses too): a pose-graph node
  // per mapped scan that moved slam_node_min_* by odometry since the last node, at the filter's
  // estimate; consecutive edges from the filter's estimates (when it snaps onto old walls the snap goes into
  // the edge and the loop edges agree with it); loop closures against old submaps. After each
  // optimisation the map is rebuilt from the stored mapped scans at their optimised poses and the
  // particles are moved by the correction of the newest node. The final optimised trajectory is
  // optimized_trajectory(). Off by default: the loop closer's validation keeps look-alike places out of the
  // graph, but the loop edges (submap matches on a 5 cm grid) are still less accurate than the filter's
  // relative poses, and on a long building log the optimisation bends the chain of filter steps to them.
  bool slam_loop_closure = false;
  double slam_node_min_distance_m = 0.2;
  double slam_node_min_angle_rad = 0.0873;  // 5 degrees
  int slam_loop_beam_stride = 2;             // matching points: every n-th beam
  double slam_loop_match_sigma_xy_m = 0.02, slam_loop_match_sigma_theta_rad = 0.01;
  // An edge's standard deviations grow to its disagreement with odometry (the filter's step
  // minus odometry's step), so that a snap onto old walls is a loose edge the loop closures can stretch.
  bool slam_loop_loosen_snaps = true;
  // False: the graph is optimised but the live filter and map are left alone (the optimised poses are
  // only in optimized_trajectory()), which separates the optimisation's accuracy from its feedback.
  bool slam_loop_live_correction = true;
  // The filter drifts less than graph SLAM's front end before it comes back, so the loop search is
  // narrower than graph SLAM's, which keeps look-alike corridors one corridor apart out of the window;
  // smaller submaps (short corridors). Loop matches that slide (a corridor) are rejected.
  LoopCloserParams slam_loop = full_slam_loop_defaults();
};
// The configuration file's keys (slam_main --print-config): mapping, filter, map publishing, full SLAM and
// its loop closure, by name with docs and ranges.
ParamSchema slam_param_schema(SlamParams* p);

struct SlamStats {
  int64_t scans_received = 0;
  int64_t scans_processed = 0;
  int64_t scans_rejected = 0;       // unusable lidar_t (see scan_from_msg)
  int64_t scans_without_pose = 0;   // dropped: no pose around their time
  int64_t scans_overflowed = 0;     // dropped: too many pending scans
  int64_t poses_received = 0;
  int64_t poses_out_of_order = 0;   // not after the newest pose: ignored
  int64_t odometry_received = 0;
  int64_t odometry_jumps = 0;        // implausible steps taken as odometry resets (no motion)
  int64_t odometry_rejected = 0;     // odometry with a NaN or infinite field: ignored
  int64_t odometry_out_of_order = 0; // not after the newest odometry (a duplicate, or time went backwards): ignored
  int64_t odometry_disagreements = 0;  // steps the scans corrected far beyond the odometry's noise (OdometryCheck)
  int64_t odometry_frozen_scans = 0;   // scans of still odometry while the scans showed motion (OdometryCheck)
  int64_t scans_out_of_order = 0;    // utime not after the previous scan's (time went backwards): dropped
  int64_t scans_stamp_outliers = 0;     // utime far from the scan stream's recent stamps: dropped
  int64_t odometry_stamp_outliers = 0;  // the same for ODOMETRY
  int64_t poses_stamp_outliers = 0;     // the same for the pose input (mapping-only)
  int64_t stream_restarts = 0;          // input streams that restarted elsewhere in time (followed)
  int64_t scans_without_returns = 0;    // scans with no valid beam: the pose follows odometry, not mapped
  int64_t scans_dropped_busy = 0;       // live: dropped unprocessed while a newer scan waited (on_lidar_dropped)
  int64_t maps_published = 0;
  int64_t hits_outside_map = 0;     // end points clipped at the map edge
  int64_t map_growths = 0;          // growing map: scans that made it grow
  int64_t maps_deferred = 0;        // SLAM_MAP updates held back by the size budget
  int64_t beams_from_outside = 0;   // beams whose origin was outside the map
  int64_t first_scan_utime = 0, last_scan_utime = 0;
  double last_scan_period_s = 0.0;  // the period used to spread the last scan's beam times
  // Localization and full SLAM.
  int64_t filter_updates = 0;       // scans the filter weighted (not skipped as stationary)
  int64_t scans_lost = 0;           // scans after which quality().lost was set
  int64_t scans_mapped = 0;         // full SLAM: scans added to the map
  bool robot_moved = false;         // full SLAM: odometry left the first scan's pose by slam_map_min_*
  int64_t particles_published = 0;
  int64_t ml_rejected = 0;          // full SLAM: most-likely-pose climbs that went too far (filter's kept)
  int64_t beams_unmapped = 0;       // full SLAM: beams scored as no-returns (end in unmapped space)
  // Full SLAM loop closure.
  int64_t graph_nodes = 0, loop_attempts = 0, loop_closures = 0, optimizations = 0;
  int64_t local_matches_rejected = 0;  // scan-matching front end: local matches that fell back to odometry
  double max_correction_m = 0;         // largest move of the newest node by an optimisation
  int64_t resamples = 0, injected = 0;
  double sum_log_likelihood_per_beam = 0;  // over filter updates (mean = sum / filter_updates)
  double min_effective_sample_size = 0;
};

// Where the outputs go (the adapters set them; unset = dropped).
struct SlamOutputs {
  std::function<void(const pose_xyt_t&, int64_t event_utime)> pose;
  std::function<void(const occupancy_grid_t&, int64_t event_utime)> map;
  std::function<void(const particles_t&, int64_t event_utime)> particles;
  std::function<void(const std::string&)> warning;  // each kind of problem is reported once
};

class SlamSystem {
 public:
  // Throws std::invalid_argument for a mode not implemented yet or bad parameters.
  SlamSystem(const SlamParams& params, SlamOutputs outputs);

  void on_lidar(const lidar_t& msg, int64_t event_utime);
  // A scan the live adapter dropped unprocessed (it could not keep up): counted, and its stamp still
  // measures the scan period and checks the scan stream's clock.
  void on_lidar_dropped(const lidar_t& msg, int64_t event_utime);
  // The pose input of mapping-only mode (SLAM_POSE, or TRUE_POSE with --pose-channel).
  void on_pose(const pose_xyt_t& msg, int64_t event_utime);
  void on_odometry(const odometry_t& msg, int64_t event_utime);
  // End of input: processes the scans still waiting (extrapolating poses within the tolerance) and
  // publishes the final map.
  void finish(int64_t event_utime);

  const OccupancyGrid& map() const { return map_; }
  const SlamStats& stats() const { return stats_; }
  // Full SLAM on a log where the robot never moved: one scan mapped, nothing to localize against.
  bool stationary() const {
    return params_.mode == SlamMode::kFullSlam && stats_.scans_processed > 0 && !stats_.robot_moved;
  }
  const SlamParams& params() const { return params_; }
  // Every pose used for a processed scan, stamped with the scan's END time (the time it is valid at;
  // SLAM_POSE carries the scan's utime). Empty in mapping-only.
  const std::vector<TimedPose>& trajectory() const { return trajectory_; }
  // Full SLAM with loop closure: the same poses at the optimised graph (each relative to the node it
  // was attached to); empty otherwise.
  std::vector<TimedPose> optimized_trajectory() const;
  bool loop_closure_ran() const {
    return params_.mode == SlamMode::kFullSlam && (params_.slam_loop_closure || scan_match_ != nullptr);
  }
  const ParticleFilter& filter() const { return filter_; }

  // A copy of `scan` whose beam angles carry the pose stream's heading deviation, at each beam's time,
  // from the constant-rate interpolation between start and end (SlamParams::deskew_turn_rate_changes).
  static void deskew_heading_changes(const LaserScan& scan, const PoseBuffer& poses, const Pose2D& start,
                                     const Pose2D& end, LaserScan* out);

 private:
  void process_ready(int64_t event_utime, bool at_end);
  void process_scan(const LaserScan& scan, const Pose2D& start, const Pose2D& end, int64_t event_utime);
  // Localization / full SLAM: the estimate at the scan's end from the odometry at its start and end.
  Pose2D localize(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end, bool* map_it);
  // odom_end: the odometry at the scan's end (full SLAM's node spacing).
  void map_scan(const LaserScan& scan, const Pose2D& start, const Pose2D& end, const Pose2D& odom_end);
  Pose2D most_likely_pose(const Pose2D& start);
  const LaserScan& gate_unmapped_beams(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end);
  // Full SLAM loop closure: the node bookkeeping for a mapped scan (rays in its end-pose frame).
  void add_to_graph(const std::vector<ScanRay>& rays, const Pose2D& pose, const Pose2D& odom_end);
  // After an optimisation: move the filter by the newest node's correction, rebuild the map.
  void apply_optimization(const Pose2D& newest_before);
  // Full SLAM, scan-matching front end: the scan's end pose; maps into map_.
  Pose2D match_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end);
  void count_mapping(const MappingStats& ms);
  void publish_particles(int64_t utime, int64_t event_utime);
  void publish_map(int64_t utime, int64_t event_utime);
  // SLAM_MAP's size budget (SlamParams::map_publish_cells_per_scan) allows a map now.
  bool map_within_budget() const;
  void warn_once(const std::string& key, const std::string& text);

  SlamParams params_;
  SlamOutputs out_;
  Mapper mapper_;
  OccupancyGrid map_;
  PoseBuffer poses_;      // the pose input (mapping-only)
  PoseBuffer odometry_;   // for the action model of localization and full SLAM
  OdometryContinuity odometry_continuity_;  // odometry resets become no motion
  OdometryCheck odometry_check_;            // odometry the scans contradict (counted, said once)
  Pose2D check_odometry_, check_estimate_;  // the previous scan's odometry and estimate
  bool have_check_ = false;
  void check_odometry(const LaserScan& scan, const Pose2D& odometry_end, const Pose2D& estimate);
  StreamClock lidar_clock_, odometry_clock_, pose_clock_;
  // A restarted stream: what was waiting on the old one is dropped.
  void on_stream_restart(const char* stream, int64_t utime);
  // The scan stream's clock check; false for an outlier (counted).
  bool accept_scan_stamp(const lidar_t& msg, int64_t event_utime);
  ParticleFilter filter_;
  std::vector<TimedPose> trajectory_;
  Pose2D last_mapped_pose_;
  bool have_mapped_ = false;
  bool filter_has_map_ = false;    // full SLAM: the filter's sensor model has seen a map
  bool filter_map_stale_ = false;  // full SLAM: the map changed since the filter last saw it
  bool moved_before_map_ = false;  // full SLAM: scans without returns came before the first map
  std::vector<ScanRay> rays_;
  std::deque<LaserScan> pending_;
  LaserScan gated_;                // full SLAM: the scan as scored (beams into unmapped space dropped)
  Pose2D last_odom_end_;
  Pose2D ml_estimate_;             // full SLAM: the last most likely pose (slam_ml_estimate)
  Pose2D ml_odom_;                 // the odometry at the scan's end ml_estimate_ was found for
  bool have_ml_estimate_ = false;           // full SLAM: the odometry at the previous scan's end
  bool have_odom_end_ = false;
  LaserScan deskewed_;             // the scan being processed, beam angles corrected (reused buffer)
  int64_t last_scan_msg_utime_ = 0;
  bool have_scan_ = false;
  int64_t last_accepted_scan_utime_ = 0;  // utime of the newest scan taken (scans must move forward)
  bool have_accepted_scan_ = false;
  int64_t last_map_utime_ = 0;
  bool map_dirty_ = false;
  int64_t last_map_publish_scan_ = 0;  // scans_processed when SLAM_MAP was last published
  bool map_published_ = false;
  std::vector<std::string> warned_;
  SlamStats stats_;
  // Full SLAM loop closure.
  struct MappedScan {
    std::vector<ScanRay> rays;  // in the end-pose frame
    int node = 0;               // the node it is attached to
    Pose2D from_node;           // its end pose in that node's frame
  };
  LoopCloser loop_;
  std::vector<MappedScan> mapped_scans_;
  std::vector<int> traj_node_;        // per trajectory_ entry: its node (-1: before the first)
  std::vector<Pose2D> traj_from_node_;
  Pose2D last_node_odom_;             // odometry at the newest node
  std::vector<Point2f> node_points_;
  std::vector<ScanRay> map_rays_;
  Pose2D pending_correction_;         // set by an optimisation during map_scan, applied in process_scan
  bool corrected_ = false;
  Pose2D first_odom_end_;             // full SLAM: the odometry at the first scan's end
  std::unique_ptr<ScanMatchSlam> scan_match_;  // full SLAM, front end kScanMatch
};

}  // namespace botlab
