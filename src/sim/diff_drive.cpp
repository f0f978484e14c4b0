#include "sim/diff_drive.hpp"

#include <algorithm>
#include <cmath>

namespace botlab {
namespace {

double ramp(double current, double target, double max_change) {
  return current + std::clamp(target - current, -max_change, max_change);
}

}  // namespace

Pose2D integrate_arc(const Pose2D& p, double v, double w, double dt) {
  const double dth = w * dt;
  if (std::abs(dth) < 1e-9) {
    const double mid = p.theta + 0.5 * dth;
    return {p.x + v * dt * std::cos(mid), p.y + v * dt * std::sin(mid), wrap_angle(p.theta + dth)};
  }
  // Probabilistic Robotics eq. 5.9 with the noise terms set to zero.
  const double r = v / w;
  return {p.x - r * std::sin(p.theta) + r * std::sin(p.theta + dth),
          p.y + r * std::cos(p.theta) - r * std::cos(p.theta + dth), wrap_angle(p.theta + dth)};
}

void DiffDrive::set_command(double v, double w) {
  cmd_v_ = std::isfinite(v) ? std::clamp(v, -p_.max_v, p_.max_v) : 0.0;
  cmd_w_ = std::isfinite(w) ? std::clamp(w, -p_.max_w, p_.max_w) : 0.0;
}

void DiffDrive::reset(const Pose2D& pose) {
  pose_ = pose;
  v_ = w_ = 0;
}

DriveStep DiffDrive::step(double dt, const World& world) {
  DriveStep s;
  s.before = pose_;
  v_ = ramp(v_, cmd_v_, p_.max_accel * dt);
  w_ = ramp(w_, cmd_w_, p_.max_ang_accel * dt);
  const Pose2D next = integrate_arc(pose_, v_, w_, dt);
  const bool moves = next.x != pose_.x || next.y != pose_.y;
  if (moves && world.disc_collides(next.x, next.y, p_.robot_radius)) {
    s.collided = true;
    v_ = w_ = 0;
    s.after = pose_;
    return s;
  }
  s.v = v_;
  s.w = w_;
  pose_ = next;
  s.after = pose_;
  return s;
}

}  // namespace botlab
