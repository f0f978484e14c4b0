#pragma once
// Localization-only: Monte Carlo localization (slam/particle_filter.hpp) on a fixed map, driven by
// odometry (the action model) and the scans (the sensor model). The particles start around
// SlamParams::initial_pose, or over the map's free space with SlamParams::global_init.
#include <vector>

#include "slam/slam_estimator.hpp"

namespace botlab {

class Localizer : public SlamEstimator {
 public:
  // Throws std::invalid_argument when the map has no occupied cell (or, for a global start, no free one).
  Localizer(const SlamParams& params, OccupancyGrid map);

  // odom_start / odom_end: the odometry at the scan's start and end; the pose is the filter's estimate.
  EstimatorStep add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end) override;
  const OccupancyGrid& map() const override { return map_; }
  const std::vector<Particle>* particles() const override { return &filter_.particles(); }
  const FilterQuality* filter_quality() const override { return &filter_.quality(); }

 private:
  OccupancyGrid map_;
  ParticleFilter filter_;
};

}  // namespace botlab
