#include "common/odometry_continuity.hpp"

#include <cmath>

#include "common/angles.hpp"

namespace botlab {

std::optional<TimedPose> OdometryContinuity::correct(const TimedPose& raw, bool* jumped) {
  *jumped = false;
  if (!std::isfinite(raw.pose.x) || !std::isfinite(raw.pose.y) || !std::isfinite(raw.pose.theta)) return std::nullopt;
  if (std::fabs(raw.pose.x) > params_.max_abs_coordinate_m || std::fabs(raw.pose.y) > params_.max_abs_coordinate_m)
    return std::nullopt;
  if (restarting_ && have_last_) {
    // The first message of a restarted stream: no motion from the last continuous pose.
    correction_ = compose(compose(correction_, last_raw_.pose), inverse(raw.pose));
    restarting_ = false;
    last_raw_ = raw;
    return TimedPose{raw.utime, compose(correction_, raw.pose)};
  }
  restarting_ = false;
  if (have_last_ && raw.utime <= last_raw_.utime) return TimedPose{raw.utime, compose(correction_, raw.pose)};
  if (params_.enabled && have_last_) {
    // In double: stamps from a corrupt message may lie further apart than int64 can subtract.
    const double dt = (static_cast<double>(raw.utime) - static_cast<double>(last_raw_.utime)) * 1e-6;
    const double step_m = distance(last_raw_.pose, raw.pose);
    const double step_rad = std::fabs(angle_diff(raw.pose.theta, last_raw_.pose.theta));
    if (step_m > params_.max_speed_mps * dt + params_.translation_allowance_m ||
        step_rad > params_.max_turn_rate_radps * dt + params_.rotation_allowance_rad) {
      // No motion across the jump: the new raw pose maps onto the previous continuous pose.
      const Pose2D previous = compose(correction_, last_raw_.pose);
      correction_ = compose(previous, inverse(raw.pose));
      ++jumps_;
      last_jump_m_ = step_m;
      last_jump_rad_ = step_rad;
      *jumped = true;
    }
  }
  have_last_ = true;
  last_raw_ = raw;
  return TimedPose{raw.utime, compose(correction_, raw.pose)};
}

void OdometryContinuity::restart() { restarting_ = true; }

}  // namespace botlab
