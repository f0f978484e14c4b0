#pragma once
// Full SLAM's scan-matching front end (slam_main slam.front_end: scan_match): graph SLAM
// (slam/graph_slam.hpp: scan matching against a rolling local map, a pose graph, loop closure) fed one
// scan at a time, with the occupancy grid it maps into (slam/scan_match_estimator.hpp puts it behind
// SlamSystem). Each new pose-graph node's scan is mapped at its estimate as it comes (the map grows).
// After an optimisation the map is rebuilt from every node scan at the optimised poses, when it is next
// asked for: a rebuild costs a pass over every node scan, and offline runs that publish no map would
// otherwise spend most of their time rebuilding maps nobody reads. The grid asked for is the same
// whenever it is asked. Poses are in the map frame, the graph's first node at `initial_pose`. Plain
// library: project types in and out.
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
  bool optimized = false;  // the graph was optimised (the map is rebuilt when next asked for)
};

class ScanMatchSlam {
 public:
  // `mapping` is the mapper of the map (its grow settings included); `map` the grid before any scan.
  ScanMatchSlam(const GraphSlamParams& params, const MappingParams& mapping, const Pose2D& initial_pose,
                OccupancyGrid map);

  // One scan with the odometry at its start and end. *mapping_stats gets what mapping did since the
  // last call (a rebuild included).
  ScanMatchSlamStep add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end,
                             MappingStats* mapping_stats);
  // The final optimisation; true when it changed the graph (and so the map).
  bool finish();

  // The map at the current graph (rebuilt here first when an optimisation moved the nodes).
  const OccupancyGrid& map() const;
  // Every scan's end pose at the final (current) graph, stamped with the scan's end time.
  std::vector<TimedPose> optimized_trajectory() const;
  const GraphSlam& graph_slam() const { return slam_; }

 private:
  Pose2D to_map(const Pose2D& graph_pose) const { return compose(initial_, graph_pose); }
  // Maps the node scans not yet in the grid (all of them, into a cleared grid, when stale).
  void update_map() const;

  GraphSlam slam_;
  Pose2D initial_;
  // The map is a cache of the graph's node scans at their current poses, brought up to date on demand.
  struct MapCache {
    OccupancyGrid grid;
    Mapper mapper;
    int mapped_nodes = 0;   // nodes whose scans are in the grid at their current poses
    int counted_nodes = 0;  // nodes whose clipped beams are in the counts
    bool stale = false;    // an optimisation moved the nodes since they were mapped
    MappingStats stats;    // what mapping did since add_scan last reported it
  };
  mutable MapCache map_;
};

}  // namespace botlab
