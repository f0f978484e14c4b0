// Full SLAM with the particle filter: the first scan makes the map at the initial pose, a robot that has
// not moved maps nothing new, a drive through the room stays on the walls it mapped, and odometry that
// misreads every step is followed by the scans.
#include <gtest/gtest.h>

#include <random>

#include "common/angles.hpp"
#include "slam/filter_slam.hpp"
#include "slam/mcl_test_world.hpp"

using namespace botlab;

namespace {
SlamParams slam_params() {
  SlamParams p;
  p.mode = SlamMode::kFullSlam;
  p.pf.num_particles = 100;
  p.pf.seed = 5;
  p.initial_pose = mcltest::truth_at(0.0);  // the map frame is the room's
  return p;
}
}  // namespace

TEST(FilterSlam, TheFirstScanIsMappedAtTheInitialPoseAndAStillRobotMapsNothingMore) {
  const auto boxes = mcltest::room();
  const SlamParams p = slam_params();
  FilterSlam slam(p);
  std::mt19937 rng(3);
  const auto still = [](double) { return mcltest::truth_at(0.0); };
  const LaserScan first = mcltest::simulate_scan(boxes, still, 0.0, {}, rng);
  const EstimatorStep s1 = slam.add_scan(first, Pose2D{}, Pose2D{});
  EXPECT_TRUE(s1.map_changed);
  EXPECT_EQ(s1.pose.x, p.initial_pose.x);
  EXPECT_EQ(s1.pose.theta, p.initial_pose.theta);
  EXPECT_EQ(s1.quality, nullptr) << "nothing to weight against before the first map";
  // The box east of the start (x = 3.0 .. 3.3 at its y) is mapped.
  const GridGeometry& g = slam.map().geometry();
  int occupied = 0;
  for (double x = 2.9; x <= 3.1; x += 0.05) {
    const CellIndex c = g.world_to_cell(x, p.initial_pose.y);
    occupied += g.contains(c) && slam.map()(c.x, c.y) > 0;
  }
  EXPECT_GT(occupied, 0);
  const LaserScan second = mcltest::simulate_scan(boxes, still, 0.2, {}, rng);
  const EstimatorStep s2 = slam.add_scan(second, Pose2D{}, Pose2D{});
  EXPECT_FALSE(s2.map_changed) << "no motion since the mapped scan";
  EXPECT_LT(distance(s2.pose, p.initial_pose), 0.02);
  EXPECT_TRUE(slam.optimized_trajectory({{1, s1.pose}, {2, s2.pose}}).empty()) << "no loop closure";
}

TEST(FilterSlam, ADriveStaysOnTheWallsItMapped) {
  const auto boxes = mcltest::room();
  FilterSlam slam(slam_params());
  mcltest::Odometry odometry(11);
  std::mt19937 rng(3);
  const double period = 0.2;
  int mapped = 0;
  Pose2D estimate;
  for (int k = 0; k < 50; ++k) {  // 10 s, about 2.5 m along the loop
    const double t0 = period * k;
    const LaserScan scan = mcltest::simulate_scan(boxes, mcltest::truth_at, t0, {}, rng);
    const Pose2D start = odometry.at(mcltest::truth_at, t0), end = odometry.at(mcltest::truth_at, t0 + period);
    const EstimatorStep step = slam.add_scan(scan, start, end);
    mapped += step.map_changed ? 1 : 0;
    estimate = step.pose;
  }
  EXPECT_GT(mapped, 40);  // the robot moves more than slam_map_min_* every scan
  const Pose2D truth = mcltest::truth_at(50 * period);
  EXPECT_LT(distance(estimate, truth), 0.1);
  EXPECT_LT(std::fabs(angle_diff(estimate.theta, truth.theta)), 0.05);
  ASSERT_NE(slam.particles(), nullptr);
  EXPECT_EQ(slam.particles()->size(), 100u);  // full SLAM keeps its particle count (no KLD sampling)
}

namespace {
// A drive through the room on odometry that misreads each step (reads trans_scale of the distance and
// rot_scale of the turn), a scan every `period` s: the largest distance of an estimate from the truth.
double error_on_misread_odometry(bool scan_steps, double trans_scale, double rot_scale, double period) {
  const auto boxes = mcltest::room();
  SlamParams p = slam_params();
  p.slam_scan_steps = scan_steps;
  FilterSlam slam(p);
  mcltest::Odometry odometry(11, trans_scale, rot_scale, 0.0);
  std::mt19937 rng(3);
  const int n = static_cast<int>(10.0 / period);
  double worst = 0;
  for (int k = 0; k < n; ++k) {
    const LaserScan scan = mcltest::simulate_scan(boxes, mcltest::truth_at, period * k, {}, rng);
    const double t0 = 1e-6 * static_cast<double>(scan.start_utime()), t1 = 1e-6 * static_cast<double>(scan.end_utime());
    const Pose2D start = odometry.at(mcltest::truth_at, t0), end = odometry.at(mcltest::truth_at, t1);
    worst = std::max(worst, distance(slam.add_scan(scan, start, end).pose, mcltest::truth_at(t1)));
  }
  EXPECT_EQ(slam.stats().scan_steps, scan_steps ? n : 0);
  return worst;
}
}  // namespace

TEST(FilterSlam, OdometryThatMisreadsEveryStepIsFollowedByTheScans) {
  // A scan a second, 25 cm apart, on wheels that read half of each step and half of each turn.
  const double with_scans = error_on_misread_odometry(true, 0.5, 0.5, 1.0);
  const double without = error_on_misread_odometry(false, 0.5, 0.5, 1.0);
  EXPECT_LT(with_scans, 0.1);
  EXPECT_LT(with_scans, 0.5 * without) << "without the matched steps: " << without;
}

namespace {
// Down a featureless corridor (walls 1.4 m apart, no end within the lidar's reach) at 0.4 m/s for 10 s on
// exact odometry: the largest along-corridor error of the estimate.
double corridor_along_error(double min_information_ratio, int64_t* degenerate) {
  const std::vector<mcltest::Box> walls = {{-40.0, -0.8, 40.0, -0.7}, {-40.0, 0.7, 40.0, 0.8}};
  const auto truth = [](double t) { return Pose2D{0.4 * t, 0.0, 0.0}; };
  SlamParams p = slam_params();
  p.initial_pose = truth(0.2);  // the first scan's end
  p.slam_ml_min_information_ratio = min_information_ratio;
  FilterSlam slam(p);
  mcltest::Odometry odometry(11, 1.0, 1.0, 0.0);
  std::mt19937 rng(3);
  double worst = 0;
  for (int k = 0; k < 50; ++k) {
    const LaserScan scan = mcltest::simulate_scan(walls, truth, 0.2 * k, {}, rng);
    const double t0 = 1e-6 * static_cast<double>(scan.start_utime()), t1 = 1e-6 * static_cast<double>(scan.end_utime());
    const Pose2D est = slam.add_scan(scan, odometry.at(truth, t0), odometry.at(truth, t1)).pose;
    worst = std::max(worst, std::fabs(est.x - truth(t1).x));
  }
  *degenerate = slam.stats().ml_degenerate;
  return worst;
}
}  // namespace

TEST(FilterSlam, AlongAFeaturelessCorridorTheEstimateFollowsOdometry) {
  int64_t degenerate_on = 0, degenerate_off = 0;
  const double on = corridor_along_error(0.1, &degenerate_on);
  const double off = corridor_along_error(0.0, &degenerate_off);
  EXPECT_GT(degenerate_on, 40) << "the corridor's axis is the unfixed direction at nearly every scan";
  EXPECT_EQ(degenerate_off, 0);
  EXPECT_LT(on, 0.03) << "without the remapping: " << off;
  EXPECT_LT(on, 0.25 * off) << "without the remapping: " << off;
}
