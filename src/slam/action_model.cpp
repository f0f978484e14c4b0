#include "slam/action_model.hpp"

#include <cmath>

namespace botlab {

ParamSchema action_model_param_schema(ActionModelParams* p) {
  ParamSchema s;
  s.add("alpha1", &p->alpha1, "rotation noise from rotation (PR table 5.6), rad^2 per rad^2", non_negative())
      .add("alpha2", &p->alpha2, "rotation noise from translation, rad^2 per m^2", non_negative())
      .add("alpha3", &p->alpha3, "translation noise from translation, m^2 per m^2", non_negative())
      .add("alpha4", &p->alpha4, "translation noise from rotation, m^2 per rad^2", non_negative())
      .add("wide_fraction", &p->wide_fraction,
           "localization: share of the samples moved by the noise widened by wide_sigma_scale (heavy tails; 0: "
           "none; full SLAM: 0)",
           between(0.0, 1.0))
      .add("wide_sigma_scale", &p->wide_sigma_scale, "the wide samples' standard deviations, times the alphas' ones",
           between(1.0, 1e3));
  return s;
}

OdometryMotion decompose_odometry(const Pose2D& prev, const Pose2D& cur, const ActionModelParams& p) {
  OdometryMotion m;
  const double dx = cur.x - prev.x, dy = cur.y - prev.y;
  const double dist = std::hypot(dx, dy);
  const double dtheta = angle_diff(cur.theta, prev.theta);
  m.moved = dist >= p.min_trans_m || std::fabs(dtheta) >= p.min_rot_rad;
  if (!m.moved) return m;
  if (dist < p.min_trans_for_direction_m) {
    // Too short to define a direction of travel: a turn in place plus the projected displacement.
    m.rot1 = 0.0;
    m.trans = dx * std::cos(prev.theta) + dy * std::sin(prev.theta);
    m.rot2 = dtheta;
    return m;
  }
  // PR table 5.6: rot1 = atan2(y' - y, x' - x) - theta, trans = distance, rot2 = theta' - theta - rot1.
  m.rot1 = angle_diff(std::atan2(dy, dx), prev.theta);
  m.trans = dist;
  if (std::fabs(m.rot1) > kPi / 2) {
    // Driving backwards: the direction of travel is behind the robot.
    m.rot1 = wrap_angle(m.rot1 + kPi);
    m.trans = -dist;
  }
  m.rot2 = angle_diff(dtheta, m.rot1);
  return m;
}

bool ActionModel::set_motion(const Pose2D& odom_prev, const Pose2D& odom_cur) {
  motion_ = decompose_odometry(odom_prev, odom_cur, params_);
  const double r1 = motion_.rot1 * motion_.rot1, r2 = motion_.rot2 * motion_.rot2;
  const double t2 = motion_.trans * motion_.trans;
  // PR table 5.6 noise (variances), computed once per step rather than once per particle.
  sigma_rot1_ = std::sqrt(params_.alpha1 * r1 + params_.alpha2 * t2);
  sigma_trans_ = std::sqrt(params_.alpha3 * t2 + params_.alpha4 * (r1 + r2));
  sigma_rot2_ = std::sqrt(params_.alpha1 * r2 + params_.alpha2 * t2);
  return motion_.moved;
}

Pose2D ActionModel::sample(const Pose2D& pose, std::mt19937& rng) const {
  if (!motion_.moved) return pose;
  std::normal_distribution<double> unit(0.0, 1.0);
  double scale = 1.0;
  if (params_.wide_fraction > 0.0) {
    std::uniform_real_distribution<double> share(0.0, 1.0);
    if (share(rng) < params_.wide_fraction) scale = params_.wide_sigma_scale;
  }
  const double rot1 = motion_.rot1 + scale * sigma_rot1_ * unit(rng);
  const double trans = motion_.trans + scale * sigma_trans_ * unit(rng);
  const double rot2 = motion_.rot2 + scale * sigma_rot2_ * unit(rng);
  const double heading = pose.theta + rot1;
  return {pose.x + trans * std::cos(heading), pose.y + trans * std::sin(heading),
          wrap_angle(heading + rot2)};
}

}  // namespace botlab
