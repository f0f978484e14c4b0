#pragma once
// The SLAM orchestration: one object that takes the inputs (lidar scans, the pose input, odometry), decides
// when a scan can be processed, runs the estimator of its mode and emits the outputs (the pose with the
// scan's utime, the map, the particles). It speaks the project's own types and never touches an LCM
// connection, a file or a clock: the offline adapter (slam_offline.hpp) feeds it from a log file, the
// live adapter (lcm_slam_node.hpp) from LCM subscriptions, both through the conversions of slam_lcm.hpp,
// so both run exactly the same code.
// Every input carries `event_utime`, the log (or receive) time of the message; every output is
// emitted with the event time of the input that triggered it, so a recorded output log lines up with
// the input log.
//
// What stays here: the input checks (each stream's clock, order, the scan's entry check with the
// measured scan period), the pose buffers and the scans waiting for them, the heading deskew, the
// publishing cadence and size budget, the counters and the warnings. The estimate of each mode is its
// estimator's (slam/slam_estimator.hpp):
//  - mapping-only (botlab's --mapping-only): the poses come from a pose channel (SLAM_POSE or
//    TRUE_POSE) and only the map is estimated (slam/mapping_only_estimator.hpp);
//  - localization-only: Monte Carlo localization on a fixed map (slam/localizer.hpp);
//  - full SLAM: the particle filter on the map being built (slam/filter_slam.hpp), or graph SLAM's
//    scan matching (slam/scan_match_estimator.hpp).
// In localization and full SLAM a scan is processed once odometry has passed its end time.
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/laser_scan.hpp"
#include "common/odometry_continuity.hpp"
#include "common/pose.hpp"
#include "common/pose_buffer.hpp"
#include "common/scan_import.hpp"
#include "common/stream_clock.hpp"
#include "slam/occupancy_grid.hpp"
#include "slam/odometry_check.hpp"
#include "slam/particle_filter.hpp"
#include "slam/slam_estimator.hpp"
#include "slam/slam_params.hpp"

namespace botlab {

struct SlamStats {
  int64_t scans_received = 0;
  int64_t scans_processed = 0;
  int64_t scans_rejected = 0;       // unusable scan messages (see scan_from_message)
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
  int64_t scans_dropped_busy = 0;       // live: dropped unprocessed while a newer scan waited (on_scan_dropped)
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
  int64_t ml_degenerate = 0;        // full SLAM: climb directions the scan did not fix (odometry taken unless rejected)
  int64_t scan_steps = 0;           // full SLAM: scans matched for the particles' motion
  // Full SLAM loop closure.
  int64_t graph_nodes = 0, loop_attempts = 0, loop_closures = 0, optimizations = 0;
  int64_t local_matches_rejected = 0;  // scan-matching front end: local matches that fell back to odometry
  double max_correction_m = 0;         // largest move of the newest node by an optimisation
  int64_t resamples = 0, injected = 0;
  double sum_log_likelihood_per_beam = 0;  // over filter updates (mean = sum / filter_updates)
  double min_effective_sample_size = 0;
};

// Where the outputs go (the adapters set them; unset = dropped). `utime` is the scan's.
struct SlamOutputs {
  std::function<void(const TimedPose& pose, int64_t event_utime)> pose;
  std::function<void(const OccupancyGrid& map, int64_t utime, int64_t event_utime)> map;
  std::function<void(const std::vector<Particle>& particles, int64_t utime, int64_t event_utime)> particles;
  std::function<void(const std::string&)> warning;  // each kind of problem is reported once
};

class SlamSystem {
 public:
  // Throws std::invalid_argument for bad parameters.
  SlamSystem(const SlamParams& params, SlamOutputs outputs);

  void on_scan(const ScanMessage& msg, int64_t event_utime);
  // A scan the live adapter dropped unprocessed (it could not keep up): counted, and its stamp still
  // measures the scan period and checks the scan stream's clock.
  void on_scan_dropped(int64_t utime, int64_t event_utime);
  // The pose input of mapping-only mode (SLAM_POSE, or TRUE_POSE with --pose-channel).
  void on_pose(const TimedPose& pose, int64_t event_utime);
  void on_odometry(const TimedPose& odometry, int64_t event_utime);
  // End of input: processes the scans still waiting (extrapolating poses within the tolerance) and
  // publishes the final map.
  void finish(int64_t event_utime);

  const OccupancyGrid& map() const { return estimator_->map(); }
  const SlamStats& stats() const { return stats_; }
  // Full SLAM on a log where the robot never moved: one scan mapped, nothing to localize against.
  bool stationary() const {
    return params_.mode == SlamMode::kFullSlam && stats_.scans_processed > 0 && !stats_.robot_moved;
  }
  const SlamParams& params() const { return params_; }
  // Every pose used for a processed scan, stamped with the scan's END time (the time it is valid at;
  // the published pose carries the scan's utime). Empty in mapping-only.
  const std::vector<TimedPose>& trajectory() const { return trajectory_; }
  // Full SLAM with loop closure: the same poses at the optimised graph; empty otherwise.
  std::vector<TimedPose> optimized_trajectory() const { return estimator_->optimized_trajectory(trajectory_); }
  bool loop_closure_ran() const {
    return params_.mode == SlamMode::kFullSlam && (params_.slam_loop_closure || params_.front_end == SlamFrontEnd::kScanMatch);
  }
  // The particle filter's last update (localization and full SLAM with the filter; default otherwise).
  const FilterQuality& filter_quality() const;

  // A copy of `scan` whose beam angles carry the pose stream's heading deviation, at each beam's time,
  // from the constant-rate interpolation between start and end (SlamParams::deskew_turn_rate_changes).
  static void deskew_heading_changes(const LaserScan& scan, const PoseBuffer& poses, const Pose2D& start,
                                     const Pose2D& end, LaserScan* out);

 private:
  // The scan's entry checks (stamp, order, beams); false when it is dropped (counted, warned).
  bool import_scan(const ScanMessage& msg, int64_t event_utime, LaserScan* scan);
  void queue_scan(LaserScan scan);
  void process_ready(int64_t event_utime, bool at_end);
  void process_scan(const LaserScan& scan, const Pose2D& start, const Pose2D& end, int64_t event_utime);
  // The counters and warnings of one estimator step.
  void count_step(const LaserScan& scan, const Pose2D& end, const EstimatorStep& step);
  void count_filter_quality(const LaserScan& scan, const FilterQuality& q);
  void count_mapping(const MappingStats& ms);
  void copy_estimator_stats();
  void check_odometry(const LaserScan& scan, const Pose2D& odometry_end, const Pose2D& estimate);
  void publish(const LaserScan& scan, const Pose2D& pose, int64_t event_utime);
  void publish_map(int64_t utime, int64_t event_utime);
  // SLAM_MAP's size budget (SlamParams::map_publish_cells_per_scan) allows a map now.
  bool map_within_budget() const;
  void warn_once(const std::string& key, const std::string& text);
  // A restarted stream: what was waiting on the old one is dropped.
  void on_stream_restart(const char* stream, int64_t utime);
  // The scan stream's clock check; false for an outlier (counted).
  bool accept_scan_stamp(int64_t utime, int64_t event_utime);

  SlamParams params_;
  SlamOutputs out_;
  std::unique_ptr<SlamEstimator> estimator_;
  PoseBuffer poses_;      // the pose input (mapping-only)
  PoseBuffer odometry_;   // for the action model of localization and full SLAM
  OdometryContinuity odometry_continuity_;  // odometry resets become no motion
  OdometryCheck odometry_check_;            // odometry the scans contradict (counted, said once)
  Pose2D check_odometry_, check_estimate_;  // the previous scan's odometry and estimate
  bool have_check_ = false;
  StreamClock lidar_clock_, odometry_clock_, pose_clock_;
  std::vector<TimedPose> trajectory_;
  std::deque<LaserScan> pending_;
  LaserScan deskewed_;             // the scan being processed, beam angles corrected (reused buffer)
  int64_t last_scan_msg_utime_ = 0;
  bool have_scan_ = false;
  int64_t last_accepted_scan_utime_ = 0;  // utime of the newest scan taken (scans must move forward)
  bool have_accepted_scan_ = false;
  int64_t last_map_utime_ = 0;
  bool map_dirty_ = false;
  int64_t last_map_publish_scan_ = 0;  // scans_processed when SLAM_MAP was last published
  bool map_published_ = false;
  Pose2D first_odom_end_;              // full SLAM: the odometry at the first scan's end
  std::vector<std::string> warned_;
  SlamStats stats_;
};

}  // namespace botlab
