#include "slam/scan_match_slam.hpp"

#include <utility>

namespace botlab {

ScanMatchSlam::ScanMatchSlam(const GraphSlamParams& params, const MappingParams& mapping, const Pose2D& initial_pose,
                             OccupancyGrid map)
    : slam_(params), initial_(initial_pose), map_{std::move(map), Mapper(mapping), 0, 0, false, {}} {}

ScanMatchSlamStep ScanMatchSlam::add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end,
                                          MappingStats* mapping_stats) {
  const int optimizations = slam_.stats().optimizations;
  const int nodes = slam_.num_nodes();
  slam_.add_scan(scan, odom_start, odom_end);
  ScanMatchSlamStep step;
  Pose2D end;
  step.pose = slam_.latest_end_pose(&end) ? to_map(end) : initial_;
  if (slam_.stats().optimizations != optimizations) map_.stale = step.optimized = true;
  // Node scans only: the graph keeps their rays, so the same scans make the rebuilt map.
  if (!map_.stale) update_map();
  step.map_changed = step.optimized || slam_.num_nodes() != nodes;
  *mapping_stats = std::exchange(map_.stats, MappingStats{});
  return step;
}

bool ScanMatchSlam::finish() {
  const int optimizations = slam_.stats().optimizations;
  slam_.finish();
  if (slam_.stats().optimizations == optimizations) return false;
  map_.stale = true;
  return true;
}

const OccupancyGrid& ScanMatchSlam::map() const {
  update_map();
  return map_.grid;
}

void ScanMatchSlam::update_map() const {
  if (map_.stale) {
    // A growing map keeps its extent (and grows again where the optimised poses reach further).
    map_.grid = OccupancyGrid(map_.grid.geometry());
    map_.mapped_nodes = 0;
    map_.stale = false;
  }
  for (; map_.mapped_nodes < slam_.num_nodes(); ++map_.mapped_nodes) {
    const MappingStats s =
        map_.mapper.update_rays(slam_.node_rays(map_.mapped_nodes), to_map(slam_.node_pose(map_.mapped_nodes)),
                                &map_.grid);
    if (map_.mapped_nodes >= map_.counted_nodes) {  // a rebuild's clipped beams were counted before
      map_.stats.hits_outside += s.hits_outside;
      map_.stats.origins_outside += s.origins_outside;
      map_.counted_nodes = map_.mapped_nodes + 1;
    }
    map_.stats.grew = map_.stats.grew || s.grew;
    map_.stats.growth_refused = map_.stats.growth_refused || s.growth_refused;
  }
}

std::vector<TimedPose> ScanMatchSlam::optimized_trajectory() const {
  std::vector<TimedPose> out = slam_.end_trajectory();
  for (TimedPose& p : out) p.pose = to_map(p.pose);
  return out;
}

}  // namespace botlab
