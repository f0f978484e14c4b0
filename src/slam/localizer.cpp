#include "slam/localizer.hpp"

#include <stdexcept>
#include <utility>

namespace botlab {

Localizer::Localizer(const SlamParams& params, OccupancyGrid map) : map_(std::move(map)), filter_(params.pf) {
  filter_.set_map(map_);
  if (!filter_.sensor_model().map_has_obstacles())
    throw std::invalid_argument("the localization map has no occupied cell to localize against");
  if (params.global_init) {
    if (!filter_.initialize_global()) throw std::invalid_argument("the localization map has no free cell");
  } else {
    filter_.initialize_at(params.initial_pose);
  }
}

EstimatorStep Localizer::add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end) {
  EstimatorStep step;
  step.pose = step.estimate = filter_.update(scan, odom_start, odom_end);
  step.quality = &filter_.quality();
  return step;
}

}  // namespace botlab
