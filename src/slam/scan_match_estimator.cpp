#include "slam/scan_match_estimator.hpp"

namespace botlab {

ScanMatchEstimator::ScanMatchEstimator(const SlamParams& params)
    : slam_(params.graph, mapping_params_for(params), params.initial_pose, initial_map(params)) {}

EstimatorStep ScanMatchEstimator::add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end) {
  EstimatorStep step;
  const ScanMatchSlamStep s = slam_.add_scan(scan, odom_start, odom_end, &step.mapping);
  step.pose = step.estimate = s.pose;
  step.map_changed = s.map_changed;
  const GraphSlamStats& g = slam_.graph_slam().stats();
  stats_.graph_nodes = g.nodes;
  stats_.loop_attempts = g.loop_attempts;
  stats_.loop_closures = g.loop_closures;
  stats_.optimizations = g.optimizations;
  stats_.local_matches_rejected = g.local_matches_rejected;
  return step;
}

bool ScanMatchEstimator::finish() {
  if (!slam_.finish()) return false;
  stats_.optimizations = slam_.graph_slam().stats().optimizations;
  return true;
}

std::vector<TimedPose> ScanMatchEstimator::optimized_trajectory(const std::vector<TimedPose>& trajectory) const {
  (void)trajectory;
  return slam_.optimized_trajectory();
}

}  // namespace botlab
