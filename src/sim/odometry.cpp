#include "sim/odometry.hpp"

#include <cmath>

namespace botlab {

WheelEncoders::WheelEncoders(const OdometryParams& params, uint32_t seed) : p_(params), rng_(seed) {}

void WheelEncoders::update_slip(double dt) {
  if (p_.slip_sigma <= 0) return;
  // Exact discretisation of an Ornstein-Uhlenbeck process with stationary sigma.
  const double a = std::exp(-dt / p_.slip_time_constant_s);
  const double b = p_.slip_sigma * std::sqrt(1.0 - a * a);
  slip_left_ = a * slip_left_ + b * gauss_(rng_);
  slip_right_ = a * slip_right_ + b * gauss_(rng_);
}

void WheelEncoders::move(double ds, double dtheta, double dt) {
  update_slip(dt);
  const double left_travel = ds - 0.5 * dtheta * p_.true_wheelbase;
  const double right_travel = ds + 0.5 * dtheta * p_.true_wheelbase;
  const double two_pi = 2.0 * M_PI;
  left_rev_ += left_travel / (two_pi * p_.true_left_radius) * (1.0 + slip_left_);
  right_rev_ += right_travel / (two_pi * p_.true_right_radius) * (1.0 + slip_right_);
}

int64_t WheelEncoders::left_ticks() const { return static_cast<int64_t>(std::floor(left_rev_ * p_.ticks_per_rev)); }
int64_t WheelEncoders::right_ticks() const { return static_cast<int64_t>(std::floor(right_rev_ * p_.ticks_per_rev)); }

EncoderReading WheelEncoders::read(int64_t utime) {
  EncoderReading r;
  r.utime = utime;
  r.left_ticks = left_ticks();
  r.right_ticks = right_ticks();
  r.left_delta = static_cast<int>(r.left_ticks - last_left_);
  r.right_delta = static_cast<int>(r.right_ticks - last_right_);
  last_left_ = r.left_ticks;
  last_right_ = r.right_ticks;
  return r;
}

TimedPose OdometryIntegrator::update(const EncoderReading& r) {
  const double metres_per_tick = 2.0 * M_PI * p_.wheel_radius / p_.ticks_per_rev;
  const double dl = r.left_delta * metres_per_tick, dr = r.right_delta * metres_per_tick;
  const double ds = 0.5 * (dl + dr), dth = (dr - dl) / p_.wheelbase;
  const double mid = pose_.theta + 0.5 * dth;
  pose_ = {pose_.x + ds * std::cos(mid), pose_.y + ds * std::sin(mid), wrap_angle(pose_.theta + dth)};
  return {r.utime, pose_};
}

}  // namespace botlab
