#pragma once
// 2D poses (SE(2)) as plain values: composition, inverse, relative motion, interpolation.
#include <cstdint>

#include "common/angles.hpp"

namespace botlab {

struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // radians, counter-clockwise from +x, wrapped to (-pi, pi]
};

// a (+) b: the pose b, given in a's frame, expressed in the frame a is given in.
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.theta + b.theta)};
}

// The inverse transform: compose(inverse(a), a) is the identity.
inline Pose2D inverse(const Pose2D& a) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, wrap_angle(-a.theta)};
}

// The pose of `to` seen from `from` (from^-1 (+) to).
inline Pose2D relative(const Pose2D& from, const Pose2D& to) { return compose(inverse(from), to); }

// Linear interpolation of position and shortest-arc interpolation of heading; alpha in [0, 1].
inline Pose2D interpolate(const Pose2D& a, const Pose2D& b, double alpha) {
  return {a.x + alpha * (b.x - a.x), a.y + alpha * (b.y - a.y),
          wrap_angle(a.theta + alpha * angle_diff(b.theta, a.theta))};
}

inline double distance(const Pose2D& a, const Pose2D& b) { return std::hypot(b.x - a.x, b.y - a.y); }

struct TimedPose {
  int64_t utime = 0;
  Pose2D pose;
};

// The pose at time t between two timed poses (clamped to their interval). THE pose interpolation by time.
inline Pose2D interpolate_at(const TimedPose& a, const TimedPose& b, int64_t t) {
  if (b.utime <= a.utime) return b.pose;
  double alpha = static_cast<double>(t - a.utime) / static_cast<double>(b.utime - a.utime);
  alpha = alpha < 0.0 ? 0.0 : (alpha > 1.0 ? 1.0 : alpha);
  return interpolate(a.pose, b.pose, alpha);
}

}  // namespace botlab
