#include "tools/odometry_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace botlab;

namespace {
void expect_pose_near(const Pose2D& a, const Pose2D& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(angle_diff(a.theta, b.theta), 0.0, tol);
}
OdometryNoiseParams no_noise() {
  OdometryNoiseParams p;
  p.scale_error = 0.0;
  p.heading_bias_per_m = 0.0;
  return p;
}
}  // namespace

TEST(OdometryMotion, DecomposesAndRecomposesForwardBackwardAndTurns) {
  const Pose2D from{1.0, 2.0, 0.3};
  for (const Pose2D& to : {Pose2D{2.0, 2.5, 1.0}, Pose2D{0.2, 1.7, 0.4}, Pose2D{1.0, 2.0, -2.5},
                           Pose2D{-3.0, 5.0, 3.1}}) {
    const OdometryMotion m = odometry_motion(from, to);
    EXPECT_LE(std::abs(m.rot1), kPi / 2 + 1e-9);
    expect_pose_near(apply_odometry_motion(from, m), to, 1e-9);
  }
  // Straight back: a negative translation, no turn.
  const OdometryMotion back = odometry_motion({0, 0, 0}, {-1.0, 0, 0});
  EXPECT_NEAR(back.trans, -1.0, 1e-12);
  EXPECT_NEAR(back.rot1, 0.0, 1e-12);
  EXPECT_NEAR(back.rot2, 0.0, 1e-12);
  // Turning in place: all rotation in rot2.
  const OdometryMotion turn = odometry_motion({0, 0, 0}, {0, 0, 1.0});
  EXPECT_EQ(turn.trans, 0.0);
  EXPECT_NEAR(turn.rot1 + turn.rot2, 1.0, 1e-12);
}

TEST(OdometrySynthesizer, WithoutNoiseOrDriftReproducesTheTrajectory) {
  OdometrySynthesizer s(no_noise(), 7);
  for (int i = 0; i < 50; ++i) {
    const Pose2D truth{0.1 * i, std::sin(0.1 * i), wrap_angle(0.2 * i)};
    expect_pose_near(s.next(truth), truth, 1e-9);
  }
}

TEST(OdometrySynthesizer, SameSeedSameOdometryOtherSeedOther) {
  OdometryNoiseParams p;
  p.alpha1 = p.alpha2 = p.alpha3 = p.alpha4 = 0.05;
  OdometrySynthesizer a(p, 11), b(p, 11), c(p, 12);
  Pose2D pa, pb, pc;
  for (int i = 0; i < 20; ++i) {
    const Pose2D truth{0.3 * i, 0.0, 0.05 * i};
    pa = a.next(truth);
    pb = b.next(truth);
    pc = c.next(truth);
  }
  EXPECT_EQ(pa.x, pb.x);
  EXPECT_EQ(pa.theta, pb.theta);
  EXPECT_NE(pa.x, pc.x);
}

TEST(SampleOdometryMotion, TranslationNoiseHasTheModelsVariance) {
  // PR table 5.6: a pure 1 m translation gets translation variance alpha3 * 1^2 and rotation variance
  // alpha2 * 1^2 on each of rot1 and rot2.
  OdometryNoiseParams p = no_noise();
  p.alpha2 = 0.0004;  // rotation std 0.02 rad
  p.alpha3 = 0.01;    // translation std 0.1 m
  std::mt19937 rng(3);
  const OdometryMotion truth{0.0, 1.0, 0.0};
  const int n = 20000;
  double st = 0, st2 = 0, sr = 0, sr2 = 0;
  for (int i = 0; i < n; ++i) {
    const OdometryMotion m = sample_odometry_motion(truth, p, rng);
    st += m.trans;
    st2 += m.trans * m.trans;
    sr += m.rot1;
    sr2 += m.rot1 * m.rot1;
  }
  const double mt = st / n, mr = sr / n;
  EXPECT_NEAR(mt, 1.0, 0.005);
  EXPECT_NEAR(std::sqrt(st2 / n - mt * mt), 0.1, 0.005);
  EXPECT_NEAR(mr, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(sr2 / n - mr * mr), 0.02, 0.001);
}

TEST(SampleOdometryMotion, AShortMoveGetsTheNoiseOfATurnInPlace) {
  // A 2 cm sideways jitter during a 30 degree turn decomposes as rot1 = 90 deg, rot2 = -60 deg. The
  // translation noise must come from the 30 degree turn (alpha4 * turn^2), not from the two fake
  // turns (alpha4 * (rot1^2 + rot2^2), 3.8 times larger in variance).
  OdometryNoiseParams p = no_noise();
  p.alpha4 = 0.01;  // translation std 0.1 m per rad of turn
  const OdometryMotion truth = odometry_motion({0, 0, 0}, {0.0, 0.02, deg2rad(30.0)});
  ASSERT_NEAR(truth.rot1, deg2rad(90.0), 1e-9);
  std::mt19937 rng(5);
  const int n = 20000;
  double st = 0, st2 = 0;
  for (int i = 0; i < n; ++i) {
    const double t = sample_odometry_motion(truth, p, rng).trans;
    st += t;
    st2 += t * t;
  }
  const double mt = st / n;
  EXPECT_NEAR(mt, 0.02, 0.003);  // the mean motion stays the exact one
  EXPECT_NEAR(std::sqrt(st2 / n - mt * mt), 0.1 * deg2rad(30.0), 0.003);
  // With the threshold off, the PR decomposition's own turns set the variance.
  p.turn_in_place_below_m = 0.0;
  double s2 = 0;
  for (int i = 0; i < n; ++i) s2 += std::pow(sample_odometry_motion(truth, p, rng).trans - 0.02, 2);
  EXPECT_NEAR(std::sqrt(s2 / n), 0.1 * std::hypot(deg2rad(90.0), deg2rad(60.0)), 0.005);
}

TEST(OdometrySynthesizer, SystematicDriftGrowsWithDistance) {
  OdometryNoiseParams p = no_noise();
  p.scale_error = 0.02;
  p.heading_bias_per_m = 0.01;
  OdometrySynthesizer s(p, 1);
  std::vector<double> heading_error, distance_error;
  Pose2D odom;
  for (int i = 0; i <= 100; ++i) {  // 10 m straight along x in 0.1 m steps
    const Pose2D truth{0.1 * i, 0.0, 0.0};
    odom = s.next(truth);
    if (i % 25 == 0 && i > 0) heading_error.push_back(odom.theta);
  }
  EXPECT_NEAR(odom.theta, 0.1, 1e-9);  // 0.01 rad/m over 10 m
  ASSERT_EQ(heading_error.size(), 4u);
  for (size_t i = 1; i < heading_error.size(); ++i) EXPECT_GT(heading_error[i], heading_error[i - 1]);
  // The path is 2% long and bends left: the end is beyond 10 m of arc, off the x axis.
  EXPECT_GT(std::hypot(odom.x, odom.y), 10.0);
  EXPECT_GT(odom.y, 0.05);
}
