#include "tools/odometry_noise.hpp"

#include <cmath>

namespace botlab {

OdometryMotion odometry_motion(const Pose2D& from, const Pose2D& to, double min_translation_m) {
  OdometryMotion m;
  const double dx = to.x - from.x, dy = to.y - from.y;
  m.trans = std::hypot(dx, dy);
  if (m.trans >= min_translation_m) {
    m.rot1 = angle_diff(std::atan2(dy, dx), from.theta);
    if (std::abs(m.rot1) > kPi / 2) {  // driving backwards: turn less, drive a negative distance
      m.rot1 = wrap_angle(m.rot1 + kPi);
      m.trans = -m.trans;
    }
  } else {
    m.trans = 0.0;
  }
  m.rot2 = angle_diff(angle_diff(to.theta, from.theta), m.rot1);
  return m;
}

Pose2D apply_odometry_motion(const Pose2D& p, const OdometryMotion& m) {
  const double heading = p.theta + m.rot1;
  return {p.x + m.trans * std::cos(heading), p.y + m.trans * std::sin(heading),
          wrap_angle(p.theta + m.rot1 + m.rot2)};
}

OdometryMotion sample_odometry_motion(const OdometryMotion& m, const OdometryNoiseParams& p, std::mt19937& rng) {
  // sample(b2): zero-mean Gaussian of variance b2 (PR table 5.4).
  auto sample = [&rng](double variance) {
    if (variance <= 0.0) return 0.0;
    return std::normal_distribution<double>(0.0, std::sqrt(variance))(rng);
  };
  const bool turn_in_place = std::abs(m.trans) < p.turn_in_place_below_m;
  const double rot1 = turn_in_place ? 0.0 : m.rot1;
  const double rot2 = turn_in_place ? m.rot1 + m.rot2 : m.rot2;
  const double r1 = rot1 * rot1, t2 = m.trans * m.trans, r2 = rot2 * rot2;
  OdometryMotion n;
  n.rot1 = m.rot1 - sample(p.alpha1 * r1 + p.alpha2 * t2);
  n.trans = m.trans - sample(p.alpha3 * t2 + p.alpha4 * r1 + p.alpha4 * r2);
  n.rot2 = m.rot2 - sample(p.alpha1 * r2 + p.alpha2 * t2);
  n.trans *= 1.0 + p.scale_error;
  n.rot2 += p.heading_bias_per_m * std::abs(m.trans);
  return n;
}

Pose2D OdometrySynthesizer::next(const Pose2D& true_pose) {
  if (!started_) {
    started_ = true;
    last_true_ = odom_ = true_pose;
    return odom_;
  }
  const OdometryMotion truth = odometry_motion(last_true_, true_pose, params_.min_translation_m);
  odom_ = apply_odometry_motion(odom_, sample_odometry_motion(truth, params_, rng_));
  last_true_ = true_pose;
  return odom_;
}

}  // namespace botlab
