#pragma once
// Wheel encoders and dead-reckoning odometry, as on an Mbot.
//
// Truth side (WheelEncoders): the robot's true motion is split into the ground travel of each wheel
// using the TRUE wheelbase; each wheel turns by that travel over its TRUE radius, times (1 + slip),
// where slip is a random Ornstein-Uhlenbeck process per wheel (wheels slip and scrub for a while, not
// independently every millisecond). The rotation is quantised to encoder ticks.
// Robot side (OdometryIntegrator): ticks are turned back into wheel travel with the ASSUMED (nominal)
// radius and wheelbase and integrated (Probabilistic Robotics 5.4: odometry is a measurement of the
// motion, with the systematic errors of calibration and the random ones of slip). The mismatch of
// true and assumed geometry makes odometry drift systematically, like a real, imperfectly calibrated
// Mbot: heading error grows with distance and with the angle turned.
#include <cstdint>
#include <random>

#include "common/pose.hpp"

namespace botlab {

struct OdometryParams {
  // Nominal Mbot Classic geometry, as the firmware assumes it (84 mm wheels, 78:1 gears, 20-count encoders).
  double ticks_per_rev = 1560.0;       // encoder ticks per wheel revolution
  double wheel_radius = 0.042;         // m, assumed, both wheels
  double wheelbase = 0.15;             // m, assumed distance between the wheels
  // The real robot (systematic error: calibration is never perfect).
  double true_left_radius = 0.04204;   // m (+0.1 %)
  double true_right_radius = 0.04196;  // m (-0.1 %): odometry drifts left ~0.9 deg per metre
  double true_wheelbase = 0.1515;      // m (+1 %): odometry over-measures every turn by 1 %
  // Random slip: the encoder's rotation is (1 + s) times the rolling rotation, s an O-U process.
  double slip_sigma = 0.004;           // stationary standard deviation of s
  double slip_time_constant_s = 0.5;   // correlation time of s
};

// Scales the systematic error (true minus assumed radii and wheelbase) by k: 0 = perfect calibration,
// 1 = the defaults, 3 = three times worse (for studies of how much drift SLAM survives).
inline void scale_odometry_error(OdometryParams* p, double k) {
  p->true_left_radius = p->wheel_radius + k * (p->true_left_radius - p->wheel_radius);
  p->true_right_radius = p->wheel_radius + k * (p->true_right_radius - p->wheel_radius);
  p->true_wheelbase = p->wheelbase + k * (p->true_wheelbase - p->wheelbase);
}

struct EncoderReading {
  int64_t utime = 0;
  int64_t left_ticks = 0, right_ticks = 0;  // cumulative, forward positive
  int left_delta = 0, right_delta = 0;      // since the previous reading
};

class WheelEncoders {
 public:
  WheelEncoders(const OdometryParams& params, uint32_t seed);
  // The robot truly moved `ds` forward and turned `dtheta` during `dt` seconds.
  void move(double ds, double dtheta, double dt);
  // A reading at utime (deltas since the previous reading).
  EncoderReading read(int64_t utime);
  int64_t left_ticks() const;
  int64_t right_ticks() const;

 private:
  void update_slip(double dt);

  OdometryParams p_;
  double left_rev_ = 0, right_rev_ = 0;  // wheel revolutions the encoders saw
  double slip_left_ = 0, slip_right_ = 0;
  int64_t last_left_ = 0, last_right_ = 0;
  std::mt19937 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

class OdometryIntegrator {
 public:
  explicit OdometryIntegrator(const OdometryParams& params, const Pose2D& start = {}) : p_(params), pose_(start) {}
  // Integrates the tick deltas of a reading (midpoint heading); returns the pose at the reading's time.
  TimedPose update(const EncoderReading& r);
  const Pose2D& pose() const { return pose_; }

 private:
  OdometryParams p_;
  Pose2D pose_;
};

}  // namespace botlab
