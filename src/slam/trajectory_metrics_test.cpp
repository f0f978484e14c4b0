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

}  // namespace
}  // namespace botlab
