#include "sim/odometry.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/diff_drive.hpp"

using namespace botlab;

namespace {

// Drives (v, w) for `seconds` in 2 ms steps without walls; returns the odometry position error.
double drive(const OdometryParams& p, double v, double w, double seconds, uint32_t seed, Pose2D* truth = nullptr,
             Pose2D* odom = nullptr) {
  WheelEncoders enc(p, seed);
  OdometryIntegrator od(p);
  Pose2D pose;
  const int steps = static_cast<int>(seconds / 0.002);
  for (int i = 1; i <= steps; ++i) {
    const Pose2D next = integrate_arc(pose, v, w, 0.002);
    enc.move(v * 0.002, w * 0.002, 0.002);
    pose = next;
    if (i % 10 == 0) od.update(enc.read(i * 2000));
  }
  if (truth) *truth = pose;
  if (odom) *odom = od.pose();
  return distance(pose, od.pose());
}

}  // namespace

TEST(Odometry, PerfectCalibrationWithoutSlipMatchesTheTruth) {
  OdometryParams p;
  p.true_left_radius = p.true_right_radius = p.wheel_radius;
  p.true_wheelbase = p.wheelbase;
  p.slip_sigma = 0;
  Pose2D t, o;
  EXPECT_LT(drive(p, 0.3, 0.4, 10.0, 1, &t, &o), 0.005);  // tick quantisation only
  EXPECT_LT(std::abs(angle_diff(t.theta, o.theta)), 0.01);
}

TEST(Odometry, TicksAndDeltasAgree) {
  OdometryParams p;
  WheelEncoders enc(p, 2);
  int64_t sum_l = 0, sum_r = 0;
  for (int i = 0; i < 100; ++i) {
    enc.move(0.004, 0.01, 0.02);
    const EncoderReading r = enc.read(i);
    sum_l += r.left_delta;
    sum_r += r.right_delta;
    EXPECT_EQ(r.left_ticks, sum_l);
    EXPECT_EQ(r.right_ticks, sum_r);
  }
  // 0.4 m forward is about 0.4 / (2 pi 0.042) * 1560 = 2365 ticks per wheel.
  EXPECT_NEAR(0.5 * (sum_l + sum_r), 2365, 40);
  EXPECT_GT(sum_r, sum_l);  // turning left: the right wheel goes farther
}

TEST(Odometry, DriftGrowsWithDistance) {
  const OdometryParams p;  // default: systematic calibration error and slip
  double short_err = 0, long_err = 0;
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    short_err += drive(p, 0.3, 0.0, 3.0, seed);   // 0.9 m
    long_err += drive(p, 0.3, 0.0, 24.0, seed);   // 7.2 m
  }
  EXPECT_GT(short_err / 8, 0.001);
  EXPECT_GT(long_err, 4.0 * short_err);
}

TEST(Odometry, TurnsAreOverMeasuredByTheWheelbaseError) {
  OdometryParams p;
  p.slip_sigma = 0;
  Pose2D t, o;
  drive(p, 0.0, 1.0, 3.0, 1, &t, &o);  // 3 rad in place
  EXPECT_NEAR(angle_diff(o.theta, t.theta), 3.0 * (p.true_wheelbase / p.wheelbase - 1.0), 0.005);
}
