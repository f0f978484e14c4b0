#include "slam/trajectory_metrics.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "common/angles.hpp"

namespace botlab {
namespace {

std::vector<TimedPose> circle(int n, int64_t dt_us, double radius) {
  std::vector<TimedPose> v;
  for (int i = 0; i < n; ++i) {
    const double a = 0.05 * i;
    v.push_back({i * dt_us, {radius * std::sin(a), radius * (1 - std::cos(a)), wrap_angle(a)}});
  }
  return v;
}

TEST(TrajectoryMetrics, IdenticalTrajectoriesHaveZeroError) {
  const auto t = circle(50, 100000, 2.0);
  const TrajectoryErrors e = trajectory_errors(t, t);
  EXPECT_EQ(e.stats.count, 50);
  EXPECT_NEAR(e.stats.max_m, 0.0, 1e-12);
  EXPECT_NEAR(e.stats.max_heading_rad, 0.0, 1e-12);
}

TEST(TrajectoryMetrics, StartAlignmentRemovesARigidOffset) {
  const auto truth = circle(60, 100000, 2.0);
  const Pose2D offset{1.0, -2.0, 0.7};
  std::vector<TimedPose> est;
  for (const auto& p : truth) est.push_back({p.utime, compose(offset, p.pose)});
  const TrajectoryErrors aligned = trajectory_errors(est, truth);
  EXPECT_LT(aligned.stats.max_m, 1e-9);
  TrajectoryErrorParams raw;
  raw.align_start = false;
  const TrajectoryErrors plain = trajectory_errors(est, truth, raw);
  EXPECT_GT(plain.stats.mean_m, 1.0);
  EXPECT_NEAR(plain.stats.mean_heading_rad, 0.7, 1e-9);
}

TEST(TrajectoryMetrics, TruthIsInterpolatedToTheEstimateTime) {
  // Truth moves along x at 1 m/s, sampled every 100 ms; estimates in between are exact.
  std::vector<TimedPose> truth, est;
  for (int i = 0; i <= 10; ++i) truth.push_back({i * 100000, {0.1 * i, 0, 0}});
  for (int i = 0; i < 10; ++i) est.push_back({i * 100000 + 25000, {0.1 * i + 0.025, 0, 0}});
  const TrajectoryErrors e = trajectory_errors(est, truth);
  EXPECT_EQ(e.stats.count, 10);
  EXPECT_LT(e.stats.max_m, 1e-9);
}

TEST(TrajectoryMetrics, KnownErrorsGiveMeanRmseMax) {
  std::vector<TimedPose> truth, est;
  for (int i = 0; i < 4; ++i) truth.push_back({i * 1000, {double(i), 0, 0}});
  // First estimate exact (alignment = identity), then errors of 0.3, 0.4 (y), and heading 0.1.
  est = {{0, {0, 0, 0}}, {1000, {1, 0.3, 0}}, {2000, {2, -0.4, 0.1}}, {3000, {3, 0, 0}}};
  const TrajectoryErrors e = trajectory_errors(est, truth);
  EXPECT_NEAR(e.stats.mean_m, 0.7 / 4, 1e-9);
  EXPECT_NEAR(e.stats.rmse_m, std::sqrt(0.25 / 4), 1e-9);
  EXPECT_NEAR(e.stats.max_m, 0.4, 1e-9);
  EXPECT_NEAR(e.stats.max_heading_rad, 0.1, 1e-9);
}

TEST(TrajectoryMetrics, EstimatesOutsideTheTruthOrInGapsAreUnmatched) {
  std::vector<TimedPose> truth = {{0, {}}, {100000, {}}, {2000000, {}}};
  std::vector<TimedPose> est = {{-5, {}}, {50000, {}}, {1000000, {}}, {3000000, {}}};
  TrajectoryErrorParams p;
  p.max_truth_gap_us = 500000;
  const TrajectoryErrors e = trajectory_errors(est, truth, p);
  EXPECT_EQ(e.stats.count, 1);
  EXPECT_EQ(e.unmatched, 3);
}

TEST(TrajectoryMetrics, TruthTimeOffsetShiftsTheLookup) {
  // Truth stamped 200 ms late: with the offset the error vanishes, without it it is 0.2 m.
  std::vector<TimedPose> truth, est;
  for (int i = 0; i <= 40; ++i) truth.push_back({i * 50000 + 200000, {0.05 * i, 0, 0}});
  for (int i = 4; i < 30; ++i) est.push_back({i * 50000, {0.05 * i, 0, 0}});
  TrajectoryErrorParams p;
  p.align_start = false;
  EXPECT_NEAR(trajectory_errors(est, truth, p).stats.mean_m, 0.2, 1e-9);
  p.truth_time_offset_us = 200000;
  EXPECT_LT(trajectory_errors(est, truth, p).stats.max_m, 1e-9);
}

// A robot driving a rounded square at a varying speed (turns and straights, like the Mbot logs),
// sampled every dt_us from t = 0: the shape a lag estimate needs (yaw rate and speed that change).
std::vector<TimedPose> square_drive(double seconds, int64_t dt_us) {
  std::vector<TimedPose> v;
  Pose2D p;
  for (int64_t t = 0; t <= static_cast<int64_t>(seconds * 1e6); t += dt_us) {
    v.push_back({t, p});
    const double s = 1e-6 * static_cast<double>(t);
    const double phase = std::fmod(s, 4.0);  // 3 s straight, 1 s turning 90 degrees
    const double speed = phase < 3.0 ? 0.25 + 0.05 * std::sin(2.0 * s) : 0.02;
    const double yaw_rate = phase < 3.0 ? 0.0 : M_PI / 2.0;
    const double dt = 1e-6 * static_cast<double>(dt_us);
    p = compose(p, {speed * dt, 0.0, yaw_rate * dt});
  }
  return v;
}

TEST(TimeOffset, RecoversTheLagOfADelayedTruthInAnotherFrame) {
  // Truth 100 Hz, stamped 0.35 s late, in a frame rotated and shifted from the odometry's, with 2 mm
  // and 0.3 degree noise; odometry at 25 Hz reads 3 % short (wheel scale error).
  const auto robot = square_drive(20.0, 10000);
  std::mt19937 rng(7);
  std::normal_distribution<double> pos(0.0, 0.002), ang(0.0, 0.005);
  const Pose2D frame{1.5, -0.7, 0.9};
  std::vector<TimedPose> truth, odom;
  for (const TimedPose& p : robot) {
    Pose2D q = compose(frame, p.pose);
    q.x += pos(rng), q.y += pos(rng), q.theta = wrap_angle(q.theta + ang(rng));
    truth.push_back({p.utime + 350000, q});
  }
  for (std::size_t i = 0; i < robot.size(); i += 4)
    odom.push_back({robot[i].utime, {0.97 * robot[i].pose.x, 0.97 * robot[i].pose.y, robot[i].pose.theta}});
  const TimeOffsetEstimate e = estimate_time_offset(odom, truth);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.offset_s, 0.35, 0.011);
  EXPECT_GT(e.yaw_rate_correlation, 0.95);
  EXPECT_GT(e.speed_correlation, 0.5);
  EXPECT_LT(e.yaw_rate_correlation_at_zero, e.yaw_rate_correlation - 0.1);
  // A heading-only reference (an integrated gyro): the yaw rate alone finds the same lag.
  std::vector<TimedPose> gyro;
  for (const TimedPose& p : odom) gyro.push_back({p.utime, {0.0, 0.0, p.pose.theta}});
  TimeOffsetParams yaw_only;
  yaw_only.use_speed = false;
  const TimeOffsetEstimate g = estimate_time_offset(gyro, truth, yaw_only);
  ASSERT_TRUE(g.valid);
  EXPECT_NEAR(g.offset_s, 0.35, 0.011);
  // The other way round: truth early.
  for (TimedPose& p : truth) p.utime -= 600000;
  EXPECT_NEAR(estimate_time_offset(odom, truth).offset_s, -0.25, 0.011);
  // A stationary reference has nothing to correlate: no estimate.
  std::vector<TimedPose> still;
  for (const TimedPose& p : odom) still.push_back({p.utime, {}});
  EXPECT_FALSE(estimate_time_offset(still, truth).valid);
}

TEST(TimeOffset, RestampingUndoesBurstyArrivalStamps) {
  // Motion capture at 100 Hz delivered in bursts every 80 ms (stamped on arrival, 2 ms apart within a
  // burst, 0.3 s after the frames were taken): re-stamped at the constant rate, each frame is back
  // within half a burst of its time (plus the constant lag), and the position error of a perfect
  // estimate against the re-stamped truth (at the estimated lag) is far smaller than against the
  // arrival stamps.
  const auto robot = square_drive(20.0, 10000);
  std::vector<TimedPose> arrived;
  for (std::size_t i = 0; i < robot.size(); ++i) {
    const int64_t burst_end = (robot[i].utime / 80000 + 1) * 80000;
    arrived.push_back({burst_end + 300000 + 2000 * static_cast<int64_t>(i % 8), robot[i].pose});
  }
  double period = 0;
  const auto restamped = restamp_constant_rate(arrived, &period);
  EXPECT_NEAR(period, 0.010, 1e-5);
  for (std::size_t i = 0; i < robot.size(); ++i)
    EXPECT_NEAR(static_cast<double>(restamped[i].utime - robot[i].utime), 300000 + 45000, 45000) << i;
  std::vector<TimedPose> est;
  for (std::size_t i = 0; i < robot.size(); i += 20) est.push_back(robot[i]);
  const TimeOffsetEstimate e = estimate_time_offset(est, restamped);
  ASSERT_TRUE(e.valid);
  TrajectoryErrorParams p;
  p.truth_time_offset_us = static_cast<int64_t>(std::llround(e.offset_s * 1e6));
  const double restamped_err = trajectory_errors(est, restamped, p).stats.rmse_m;
  p.truth_time_offset_us = static_cast<int64_t>(std::llround(estimate_time_offset(est, arrived).offset_s * 1e6));
  const double arrival_err = trajectory_errors(est, arrived, p).stats.rmse_m;
  EXPECT_LT(restamped_err, 0.002);
  EXPECT_GT(arrival_err, 2 * restamped_err);
}

TEST(TrajectoryMetrics, BestFitAlignmentForgivesAWrongStartHeading) {
  // The estimate is the truth with its first pose 3 degrees off: start alignment rotates the whole
  // trajectory by it (errors growing with the distance from the start); the best fit does not.
  const auto truth = circle(60, 100000, 2.0);
  auto est = truth;
  est.front().pose.theta = wrap_angle(est.front().pose.theta + deg2rad(3.0));
  const TrajectoryErrors start = trajectory_errors(est, truth);
  TrajectoryErrorParams p;
  p.best_fit = true;
  const TrajectoryErrors fit = trajectory_errors(est, truth, p);
  EXPECT_GT(start.stats.max_m, 0.1);
  EXPECT_LT(fit.stats.max_m, 1e-9);
  // A known rigid offset is recovered exactly.
  const Pose2D offset{1.0, -2.0, 0.7};
  std::vector<Pose2D> from, to;
  for (const auto& q : truth) from.push_back(q.pose), to.push_back(compose(offset, q.pose));
  const Pose2D a = best_fit_alignment(from, to);
  EXPECT_NEAR(a.x, 1.0, 1e-9);
  EXPECT_NEAR(a.y, -2.0, 1e-9);
  EXPECT_NEAR(a.theta, 0.7, 1e-9);
}

}  // namespace
}  // namespace botlab
