// Full SLAM with the scan-matching front end: a drive on odometry that reads short follows the walls,
// and the optimised trajectory has a pose per scan.
#include <gtest/gtest.h>

#include <random>

#include "slam/mcl_test_world.hpp"
#include "slam/scan_match_estimator.hpp"

using namespace botlab;

TEST(ScanMatchEstimator, FollowsTheWallsOnOdometryThatReadsShort) {
  const auto boxes = mcltest::room();
  SlamParams p;
  p.mode = SlamMode::kFullSlam;
  p.front_end = SlamFrontEnd::kScanMatch;
  p.initial_pose = mcltest::truth_at(0.0);
  ScanMatchEstimator slam(p);
  mcltest::Odometry odometry(11, 0.85, 1.0, 0.0);  // 15% short, no noise
  std::mt19937 rng(3);
  const double period = 0.2;
  std::vector<TimedPose> trajectory;
  int mapped = 0;
  for (int k = 0; k < 50; ++k) {
    const double t0 = period * k;
    const LaserScan scan = mcltest::simulate_scan(boxes, mcltest::truth_at, t0, {}, rng);
    const Pose2D start = odometry.at(mcltest::truth_at, t0), end = odometry.at(mcltest::truth_at, t0 + period);
    const EstimatorStep step = slam.add_scan(scan, start, end);
    mapped += step.map_changed ? 1 : 0;
    trajectory.push_back({scan.end_utime(), step.pose});
  }
  slam.finish();
  const Pose2D truth = mcltest::truth_at(50 * period);
  EXPECT_LT(distance(trajectory.back().pose, truth), 0.1);
  EXPECT_GT(mapped, 0);
  EXPECT_GT(slam.stats().graph_nodes, 3);
  EXPECT_EQ(slam.optimized_trajectory(trajectory).size(), trajectory.size());
  EXPECT_EQ(slam.particles(), nullptr);
  EXPECT_EQ(slam.filter_quality(), nullptr);
}
