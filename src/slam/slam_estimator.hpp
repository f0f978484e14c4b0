#pragma once
// What SlamSystem asks of the estimator of its mode: one scan in (with the poses at its start and end:
// the pose input in mapping-only, odometry otherwise), the scan's pose and what happened to the map out.
// The estimators are plain libraries (project types in and out); SlamSystem keeps the input checks,
// the stream clocks, the counters and the warnings, and publishes.
//  - mapping-only: slam/mapping_only_estimator.hpp
//  - localization-only: slam/localizer.hpp
//  - full SLAM, filter front end: slam/filter_slam.hpp
//  - full SLAM, scan-matching front end: slam/scan_match_estimator.hpp
#include <algorithm>
#include <cstdint>
#include <vector>

#include "common/laser_scan.hpp"
#include "common/pose.hpp"
#include "slam/mapping.hpp"
#include "slam/occupancy_grid.hpp"
#include "slam/particle_filter.hpp"
#include "slam/slam_params.hpp"

namespace botlab {

struct EstimatorStep {
  Pose2D pose;                   // the scan's end pose, as published
  Pose2D estimate;               // the same before a loop closure moved the map frame (the odometry check's)
  bool map_changed = false;      // the scan was mapped (or the map rebuilt with it)
  MappingStats mapping;          // what mapping it did (clipped and grown) for the counters and warnings
  const FilterQuality* quality = nullptr;  // the filter's update for this scan, when it made one
};

// The counters of full SLAM's estimators (SlamStats has the same fields).
struct EstimatorStats {
  int64_t ml_rejected = 0;     // most-likely-pose climbs that went too far (the filter's kept)
  int64_t beams_unmapped = 0;  // beams scored as no-returns (end in unmapped space)
  int64_t ml_degenerate = 0;   // climb directions the scan did not fix (odometry taken unless rejected)
  int64_t scan_steps = 0;      // scans matched for the particles' motion (slam_scan_steps)
  int64_t graph_nodes = 0, loop_attempts = 0, loop_closures = 0, optimizations = 0;
  int64_t local_matches_rejected = 0;
  double max_correction_m = 0;  // largest move of the newest node by an optimisation
};

class SlamEstimator {
 public:
  virtual ~SlamEstimator() = default;
  // One scan with the poses at its start and end time, in the pose stream's frame.
  virtual EstimatorStep add_scan(const LaserScan& scan, const Pose2D& start, const Pose2D& end) = 0;
  // End of input (the last optimisation); true when the map changed.
  virtual bool finish() { return false; }
  virtual const OccupancyGrid& map() const = 0;
  // The particle filter's cloud and its last update (null: no filter).
  virtual const std::vector<Particle>* particles() const { return nullptr; }
  virtual const FilterQuality* filter_quality() const { return nullptr; }
  // Full SLAM with loop closure: `trajectory` (one pose per scan, as published) at the optimised graph.
  virtual std::vector<TimedPose> optimized_trajectory(const std::vector<TimedPose>& trajectory) const {
    (void)trajectory;
    return {};
  }
  const EstimatorStats& stats() const { return stats_; }

 protected:
  EstimatorStats stats_;
};

inline bool has_returns(const LaserScan& scan) {
  return std::any_of(scan.ranges.begin(), scan.ranges.end(), [](float r) { return r > 0.0f; });
}

// The mapper of a mode: a growing map grows in mapping-only and full SLAM (localization maps nothing).
MappingParams mapping_params_for(const SlamParams& p);
// A growing map's start: the lattice blocks covering a block-sized square centred on the pose.
OccupancyGrid start_map_around(const Pose2D& pose, const SlamParams& p);
// The map before the first scan: around the initial pose when it grows, else the fixed geometry.
OccupancyGrid initial_map(const SlamParams& p);

}  // namespace botlab
