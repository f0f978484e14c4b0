#include "slam/scan_match_slam.hpp"

namespace botlab {

ScanMatchSlam::ScanMatchSlam(const GraphSlamParams& params, const MappingParams& mapping, const Pose2D& initial_pose)
    : slam_(params), mapper_(mapping), initial_(initial_pose) {}

ScanMatchSlamStep ScanMatchSlam::add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end,
                                          OccupancyGrid* map, MappingStats* mapping_stats) {
  const int optimizations = slam_.stats().optimizations;
  slam_.add_scan(scan, odom_start, odom_end);
  ScanMatchSlamStep step;
  Pose2D end;
  step.pose = slam_.latest_end_pose(&end) ? to_map(end) : initial_;
  if (slam_.stats().optimizations != optimizations) {
    rebuild(map, mapping_stats);
    step.optimized = step.map_changed = true;
    return step;
  }
  // Node scans only: the graph keeps their rays, so the same scans make the rebuilt map.
  for (; mapped_nodes_ < slam_.num_nodes(); ++mapped_nodes_) {
    const Pose2D pose = to_map(slam_.node_pose(mapped_nodes_));
    const MappingStats s = mapper_.update_rays(slam_.node_rays(mapped_nodes_), pose, map);
    mapping_stats->hits_outside += s.hits_outside;
    mapping_stats->origins_outside += s.origins_outside;
    mapping_stats->grew = mapping_stats->grew || s.grew;
    mapping_stats->growth_refused = mapping_stats->growth_refused || s.growth_refused;
    step.map_changed = true;
  }
  return step;
}

bool ScanMatchSlam::finish(OccupancyGrid* map) {
  const int optimizations = slam_.stats().optimizations;
  slam_.finish();
  if (slam_.stats().optimizations == optimizations) return false;
  MappingStats ignored;
  rebuild(map, &ignored);
  return true;
}

void ScanMatchSlam::rebuild(OccupancyGrid* map, MappingStats* stats) {
  // A growing map keeps its extent (and grows again where the optimised poses reach further).
  *map = OccupancyGrid(map->geometry());
  for (int i = 0; i < slam_.num_nodes(); ++i) {
    const MappingStats s = mapper_.update_rays(slam_.node_rays(i), to_map(slam_.node_pose(i)), map);
    stats->grew = stats->grew || s.grew;
    stats->growth_refused = stats->growth_refused || s.growth_refused;
  }
  mapped_nodes_ = slam_.num_nodes();
}

std::vector<TimedPose> ScanMatchSlam::optimized_trajectory() const {
  std::vector<TimedPose> out = slam_.end_trajectory();
  for (TimedPose& p : out) p.pose = to_map(p.pose);
  return out;
}

}  // namespace botlab
