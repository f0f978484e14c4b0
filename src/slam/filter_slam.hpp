#pragma once
// Full SLAM with the particle filter as front end (botlab's): the filter localizes each scan on the map
// being built, and the scan is added to the map at the estimate once the robot has moved far enough
// since the last mapped scan (SlamParams::slam_map_min_*). The robot starts at initial_pose (every
// particle exactly there: it defines the map frame); the first scan with a return makes the initial map.
// The estimate is the scan's most likely pose on the map near the filter's (slam_ml_estimate); beams
// ending in unmapped space are scored as no-returns (slam_ignore_unmapped_beams). With
// slam_loop_closure a pose graph (slam/loop_closer.hpp) closes loops; each optimisation moves the
// particles by the newest node's correction and rebuilds the map from the mapped scans. With
// slam_scan_steps the particles move by scan matching's motion (SlamParams::slam_scan_steps).
#include <memory>
#include <vector>

#include "slam/graph_slam.hpp"
#include "slam/loop_closer.hpp"
#include "slam/moving_laser_scan.hpp"
#include "slam/slam_estimator.hpp"

namespace botlab {

class FilterSlam : public SlamEstimator {
 public:
  explicit FilterSlam(const SlamParams& params);

  // odom_start / odom_end: the odometry at the scan's start and end.
  EstimatorStep add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end) override;
  // With loop closure: the closures since the last optimisation are used (and the map rebuilt).
  bool finish() override;
  const OccupancyGrid& map() const override { return map_; }
  const std::vector<Particle>* particles() const override { return &filter_.particles(); }
  const FilterQuality* filter_quality() const override { return &filter_.quality(); }
  // Each pose relative to the node it was attached to, at the optimised graph (loop closure only).
  std::vector<TimedPose> optimized_trajectory(const std::vector<TimedPose>& trajectory) const override;

 private:
  // The estimate at the scan's end; *map_it: add the scan to the map; *quality: the filter's update.
  // `matched`: match_scan()'s pose, or null.
  Pose2D localize(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end, const Pose2D* matched,
                  bool* map_it, const FilterQuality** quality);
  // slam_scan_steps: the scan's end pose in the step matcher's frame (the particles' odometry), or null.
  const Pose2D* match_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end);
  // Before the first map: the pose the scan is mapped at (the initial pose, or odometry's prediction).
  Pose2D before_first_map(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end, bool* map_it);
  Pose2D refine_estimate(const Pose2D& filter_estimate, const Pose2D& odom_end);
  // The most likely pose near `start`; `prediction`: the last estimate moved by odometry.
  Pose2D most_likely_pose(const Pose2D& start, const Pose2D& prediction);
  // `climbed` without its motion along the directions the scan does not fix; `odometry_shift`: the motion
  // from `start` to `prediction` along those directions.
  Pose2D drop_degenerate(const Pose2D& start, const Pose2D& climbed, const Pose2D& prediction,
                         Pose2D* odometry_shift);
  const LaserScan& gate_unmapped_beams(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end);
  MappingStats map_scan(const LaserScan& scan, const Pose2D& start, const Pose2D& end, const Pose2D& odom_end);
  // Loop closure: the node bookkeeping for a mapped scan (rays in its end-pose frame).
  void add_to_graph(const std::vector<ScanRay>& rays, const Pose2D& pose, const Pose2D& odom_end);
  // After an optimisation: move the filter by the newest node's correction, rebuild the map (true).
  bool apply_optimization(const Pose2D& newest_before);
  void record_trajectory_node(const Pose2D& pose);

  SlamParams params_;
  Mapper mapper_;
  OccupancyGrid map_;
  ParticleFilter filter_;
  Pose2D last_mapped_pose_;
  bool have_mapped_ = false;
  bool filter_has_map_ = false;    // the filter's sensor model has seen a map
  bool filter_map_stale_ = false;  // the map changed since the filter last saw it
  bool moved_before_map_ = false;  // scans without returns came before the first map
  std::vector<ScanRay> rays_;
  LaserScan gated_;                // the scan as scored (beams into unmapped space dropped)
  Pose2D last_odom_end_;           // the odometry at the previous scan's end
  bool have_odom_end_ = false;
  Pose2D ml_estimate_;             // the last most likely pose (slam_ml_estimate)
  Pose2D ml_odom_;                 // the odometry at the scan's end ml_estimate_ was found for
  bool have_ml_estimate_ = false;
  // Loop closure.
  struct MappedScan {
    std::vector<ScanRay> rays;  // in the end-pose frame
    int node = 0;               // the node it is attached to
    Pose2D from_node;           // its end pose in that node's frame
  };
  LoopCloser loop_;
  std::vector<MappedScan> mapped_scans_;
  std::vector<int> traj_node_;        // per scan: its node (-1: before the first)
  std::vector<Pose2D> traj_from_node_;
  Pose2D last_node_odom_;             // odometry at the newest node
  std::vector<Point2f> node_points_;
  std::vector<ScanRay> map_rays_;
  Pose2D pending_correction_;         // set by an optimisation during map_scan, applied in add_scan
  bool corrected_ = false;
  // slam_scan_steps: the scan matcher (its own frame, never optimised) and its last pose.
  std::unique_ptr<GraphSlam> step_matcher_;
  Pose2D matched_;
};

}  // namespace botlab
