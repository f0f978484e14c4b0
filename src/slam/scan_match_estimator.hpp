#pragma once
// Full SLAM with graph SLAM's scan-matching front end (SlamParams::front_end kScanMatch): ScanMatchSlam
// (slam/scan_match_slam.hpp, which holds the occupancy grid it maps into) behind SlamSystem's estimator
// interface.
#include <vector>

#include "slam/scan_match_slam.hpp"
#include "slam/slam_estimator.hpp"

namespace botlab {

class ScanMatchEstimator : public SlamEstimator {
 public:
  explicit ScanMatchEstimator(const SlamParams& params);

  // odom_start / odom_end: the odometry at the scan's start and end.
  EstimatorStep add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end) override;
  bool finish() override;
  const OccupancyGrid& map() const override { return slam_.map(); }
  // The scans at the final graph (ScanMatchSlam keeps its own stamps).
  std::vector<TimedPose> optimized_trajectory(const std::vector<TimedPose>& trajectory) const override;

 private:
  ScanMatchSlam slam_;
};

}  // namespace botlab
