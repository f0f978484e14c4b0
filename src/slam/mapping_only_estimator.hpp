#pragma once
// Mapping-only (botlab's --mapping-only): the poses are given (SLAM_POSE or TRUE_POSE) and each scan
// with a return is added to the occupancy grid at them. A growing map starts around the first mapped
// pose (SlamParams::map_grows).
#include "slam/slam_estimator.hpp"

namespace botlab {

class MappingOnlyEstimator : public SlamEstimator {
 public:
  explicit MappingOnlyEstimator(const SlamParams& params);

  // start / end: the given poses at the scan's start and end; the pose is `end`.
  EstimatorStep add_scan(const LaserScan& scan, const Pose2D& start, const Pose2D& end) override;
  const OccupancyGrid& map() const override { return map_; }

 private:
  SlamParams params_;
  Mapper mapper_;
  OccupancyGrid map_;
  bool have_mapped_ = false;
};

}  // namespace botlab
