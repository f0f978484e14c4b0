#include "common/odometry_continuity.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace botlab;

namespace {
// Odometry at 50 Hz driving along x at 0.5 m/s, turning at 0.5 rad/s.
TimedPose driving(int k) {
  const double t = 0.02 * k;
  return {static_cast<int64_t>(1'000'000 + 20'000 * k), {0.5 * t, 0.0, wrap_angle(0.5 * t)}};
}
}  // namespace

TEST(OdometryContinuity, PlausibleMotionPassesUnchanged) {
  OdometryContinuity c;
  bool jumped = true;
  for (int k = 0; k < 200; ++k) {
    const TimedPose out = *c.correct(driving(k), &jumped);
    EXPECT_FALSE(jumped) << k;
    EXPECT_DOUBLE_EQ(out.pose.x, driving(k).pose.x);
    EXPECT_DOUBLE_EQ(out.pose.theta, driving(k).pose.theta);
  }
  // Two seconds without odometry at full speed is still motion, not a jump.
  const TimedPose late{driving(199).utime + 2'000'000, {driving(199).pose.x + 1.6, 0.0, driving(199).pose.theta}};
  c.correct(late, &jumped);
  EXPECT_FALSE(jumped);
  EXPECT_EQ(c.jumps(), 0);
}

TEST(OdometryContinuity, AJumpOfMetresBecomesNoMotionAndTheStreamStaysContinuous) {
  OdometryContinuity c;
  bool jumped = false;
  for (int k = 0; k < 50; ++k) c.correct(driving(k), &jumped);
  const Pose2D before = driving(49).pose;
  // From message 50 on the odometry reports its poses shifted by 4 m and turned by 1 rad (a reset).
  const Pose2D reset{-3.0, 2.5, 1.0};
  const TimedPose first = *c.correct({driving(50).utime, compose(reset, driving(50).pose)}, &jumped);
  EXPECT_TRUE(jumped);
  EXPECT_EQ(c.jumps(), 1);
  EXPECT_GT(c.last_jump_m(), 3.0);
  EXPECT_NEAR(first.pose.x, before.x, 1e-9);  // no motion across the jump
  EXPECT_NEAR(first.pose.y, before.y, 1e-9);
  EXPECT_NEAR(angle_diff(first.pose.theta, before.theta), 0.0, 1e-9);
  // Later steps are the true steps: the motion from 50 to k equals the raw odometry's.
  for (int k = 51; k < 150; ++k) {
    const TimedPose out = *c.correct({driving(k).utime, compose(reset, driving(k).pose)}, &jumped);
    EXPECT_FALSE(jumped) << k;
    const Pose2D want = relative(driving(50).pose, driving(k).pose), got = relative(first.pose, out.pose);
    EXPECT_NEAR(got.x, want.x, 1e-9) << k;
    EXPECT_NEAR(got.y, want.y, 1e-9) << k;
    EXPECT_NEAR(angle_diff(got.theta, want.theta), 0.0, 1e-9) << k;
  }
}

TEST(OdometryContinuity, AHeadingJumpIsAJumpToo) {
  OdometryContinuity c;
  bool jumped = false;
  c.correct({1'000'000, {1.0, 1.0, 0.0}}, &jumped);
  c.correct({1'020'000, {1.0, 1.0, 3.0}}, &jumped);  // 3 rad in 20 ms
  EXPECT_TRUE(jumped);
}

TEST(OdometryContinuity, OutOfOrderMessagesLeaveTheStateAlone) {
  OdometryContinuity c;
  bool jumped = false;
  c.correct({2'000'000, {0.0, 0.0, 0.0}}, &jumped);
  c.correct({1'000'000, {50.0, 0.0, 0.0}}, &jumped);  // older: passed through, not compared
  EXPECT_FALSE(jumped);
  c.correct({2'020'000, {0.01, 0.0, 0.0}}, &jumped);
  EXPECT_FALSE(jumped);
  EXPECT_EQ(c.jumps(), 0);
}

TEST(OdometryContinuity, DisabledPassesEverything) {
  OdometryContinuityParams p;
  p.enabled = false;
  OdometryContinuity c(p);
  bool jumped = false;
  c.correct({1'000'000, {0.0, 0.0, 0.0}}, &jumped);
  const TimedPose out = *c.correct({1'020'000, {5.0, 0.0, 0.0}}, &jumped);
  EXPECT_FALSE(jumped);
  EXPECT_DOUBLE_EQ(out.pose.x, 5.0);
}

TEST(OdometryContinuity, NonFinitePosesAreRefusedAndForgotten) {
  OdometryContinuity c;
  bool jumped = false;
  ASSERT_TRUE(c.correct({1'000'000, {1.0, 0.0, 0.0}}, &jumped));
  EXPECT_FALSE(c.correct({1'020'000, {std::nan(""), 0.0, 0.0}}, &jumped));
  EXPECT_FALSE(c.correct({1'040'000, {1.0, INFINITY, 0.0}}, &jumped));
  const auto next = c.correct({1'060'000, {1.01, 0.0, 0.0}}, &jumped);  // compared with the last good one
  ASSERT_TRUE(next);
  EXPECT_FALSE(jumped);
  EXPECT_DOUBLE_EQ(next->pose.x, 1.01);
}

TEST(OdometryContinuity, RoughImportedStepsAreNotJumps) {
  // The corrected Intel log with synthetic odometry noise: up to 0.9 m and 0.7 rad between messages
  // stamped 10 ms apart. Not physical, but real data the project benchmarks on: not a reset.
  OdometryContinuity c;
  bool jumped = true;
  c.correct({1'000'000, {0.0, 0.0, 0.0}}, &jumped);
  c.correct({1'010'000, {0.9, 0.0, 0.7}}, &jumped);
  EXPECT_FALSE(jumped);
  c.correct({1'020'000, {0.9, 2.5, 0.7}}, &jumped);  // 2.5 m in 10 ms: a reset
  EXPECT_TRUE(jumped);
}

TEST(OdometryContinuity, ARestartedStreamContinuesFromTheLastPose) {
  OdometryContinuity c;
  bool jumped = false;
  for (int k = 0; k < 50; ++k) c.correct(driving(k), &jumped);
  const Pose2D before = driving(49).pose;
  c.restart();
  // The robot rebooted: its odometry starts again at zero, stamped an hour earlier.
  const TimedPose first = *c.correct({driving(0).utime - 3'600'000'000, {0.0, 0.0, 0.0}}, &jumped);
  EXPECT_NEAR(first.pose.x, before.x, 1e-9);
  EXPECT_NEAR(first.pose.y, before.y, 1e-9);
  const TimedPose next = *c.correct({driving(1).utime - 3'600'000'000, {0.01, 0.0, 0.0}}, &jumped);
  EXPECT_FALSE(jumped);
  EXPECT_NEAR(distance(next.pose, first.pose), 0.01, 1e-9);
}

TEST(OdometryContinuity, AbsurdCoordinatesAreRefused) {
  OdometryContinuity c;
  bool jumped = false;
  ASSERT_TRUE(c.correct({1'000'000, {1.0, 0.0, 0.0}}, &jumped));
  EXPECT_FALSE(c.correct({1'020'000, {3e30, 0.0, 0.0}}, &jumped));
  EXPECT_FALSE(c.correct({1'040'000, {1.0, -1e9, 0.0}}, &jumped));
  const auto next = c.correct({1'060'000, {1.01, 0.0, 0.0}}, &jumped);
  ASSERT_TRUE(next);
  EXPECT_FALSE(jumped);
  EXPECT_DOUBLE_EQ(next->pose.x, 1.01);
}
