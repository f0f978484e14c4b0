#include <gtest/gtest.h>

#include <random>

#include "common/pose.hpp"

using namespace botlab;

TEST(Angles, WrapIsInHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5 + 4 * kPi), 0.5, 1e-12);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-100, 100);
  for (int i = 0; i < 1000; ++i) {
    const double a = wrap_angle(u(rng));
    EXPECT_GT(a, -kPi);
    EXPECT_LE(a, kPi);
  }
}

TEST(Angles, DiffTakesShortestArc) {
  EXPECT_NEAR(angle_diff(deg2rad(-170), deg2rad(170)), deg2rad(20), 1e-12);
  EXPECT_NEAR(angle_diff(deg2rad(170), deg2rad(-170)), deg2rad(-20), 1e-12);
}

TEST(Pose, ComposeWithInverseIsIdentity) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int i = 0; i < 100; ++i) {
    const Pose2D a{u(rng), u(rng), wrap_angle(u(rng))};
    const Pose2D b{u(rng), u(rng), wrap_angle(u(rng))};
    const Pose2D r = relative(a, b);
    const Pose2D back = compose(a, r);
    EXPECT_NEAR(back.x, b.x, 1e-9);
    EXPECT_NEAR(back.y, b.y, 1e-9);
    EXPECT_NEAR(angle_diff(back.theta, b.theta), 0.0, 1e-9);
  }
}

TEST(Pose, ComposeRotatesIntoParentFrame) {
  const Pose2D a{1, 2, kPi / 2};
  const Pose2D p = compose(a, {1, 0, 0});
  EXPECT_NEAR(p.x, 1, 1e-12);
  EXPECT_NEAR(p.y, 3, 1e-12);
  EXPECT_NEAR(p.theta, kPi / 2, 1e-12);
}

TEST(Pose, InterpolationCrossesPiTheShortWay) {
  const TimedPose a{0, {0, 0, deg2rad(170)}};
  const TimedPose b{100, {1, 2, deg2rad(-170)}};
  const Pose2D m = interpolate_at(a, b, 50);
  EXPECT_NEAR(m.x, 0.5, 1e-12);
  EXPECT_NEAR(m.y, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(m.theta), kPi, 1e-9);
  const Pose2D clamped = interpolate_at(a, b, 500);
  EXPECT_NEAR(clamped.x, 1.0, 1e-12);
}
