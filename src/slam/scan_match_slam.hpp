#pragma once
// Full SLAM's scan-matching front end (slam_main slam.front_end: scan_match): graph SLAM
// (slam/graph_slam.hpp: scan matching against a rolling local map, a pose graph, loop closure) fed one
// scan at a time (slam/scan_match_estimator.hpp holds it with the occupancy grid it maps into): each new
// pose-graph node's scan is mapped at its estimate as it comes (the map grows), and the map is rebuilt from
// every node scan at the optimised poses after each optimisation and at finish(). Poses are in the map frame, the
// graph's first node at `initial_pose`. Plain library: project types in and out.
#include <vector>

#include "common/laser_scan.hpp"
#include "common/pose.hpp"
#include "slam/graph_slam.hpp"
#include "slam/mapping.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab {

struct ScanMatchSlamStep {
  Pose2D pose;            // the scan's end pose (its estimate now)
  bool map_changed = false;
  bool optimized = false;  // the graph was optimised (the map was rebuilt)
};

class ScanMatchSlam {
 public:
  // `mapping` is the mapper of the published map (its grow settings included).
  ScanMatchSlam(const GraphSlamParams& params, const MappingParams& mapping, const Pose2D& initial_pose);

  // One scan with the odometry at its start and end; maps into *map (the caller's grid, grown as needed).
  ScanMatchSlamStep add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end,
                             OccupancyGrid* map, MappingStats* mapping_stats);
  // The final optimisation; true when it changed the graph (*map is rebuilt then).
  bool finish(OccupancyGrid* map);

  // Every scan's end pose at the final (current) graph, stamped with the scan's end time.
  std::vector<TimedPose> optimized_trajectory() const;
  const GraphSlam& graph_slam() const { return slam_; }

 private:
  Pose2D to_map(const Pose2D& graph_pose) const { return compose(initial_, graph_pose); }
  void rebuild(OccupancyGrid* map, MappingStats* stats);

  GraphSlam slam_;
  Mapper mapper_;
  Pose2D initial_;
  int mapped_nodes_ = 0;
};

}  // namespace botlab
