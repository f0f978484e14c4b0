#include "slam/mapping_only_estimator.hpp"

namespace botlab {

MappingOnlyEstimator::MappingOnlyEstimator(const SlamParams& params)
    : params_(params), mapper_(mapping_params_for(params)), map_(initial_map(params)) {}

EstimatorStep MappingOnlyEstimator::add_scan(const LaserScan& scan, const Pose2D& start, const Pose2D& end) {
  EstimatorStep step;
  step.pose = step.estimate = end;
  if (!has_returns(scan)) return step;
  if (params_.map_grows && !have_mapped_) map_ = start_map_around(end, params_);
  step.mapping = mapper_.update(scan, start, end, &map_);
  step.map_changed = true;
  have_mapped_ = true;
  return step;
}

}  // namespace botlab
