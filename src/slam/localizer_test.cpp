// Localization-only: the filter on a fixed map follows the robot from its known start; a map with
// nothing to localize against is refused.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "common/angles.hpp"
#include "slam/localizer.hpp"
#include "slam/mcl_test_world.hpp"

using namespace botlab;

namespace {
SlamParams localization_params() {
  SlamParams p;
  p.mode = SlamMode::kLocalizationOnly;
  p.pf.num_particles = 300;
  p.pf.seed = 5;
  p.initial_pose = mcltest::truth_at(0.0);
  return p;
}
}  // namespace

TEST(Localizer, FollowsTheRobotOnTheMap) {
  const auto boxes = mcltest::room();
  Localizer loc(localization_params(), mcltest::room_map(boxes));
  mcltest::Odometry odometry(11);
  std::mt19937 rng(3);
  const double period = 0.2;
  int updates = 0;
  Pose2D estimate;
  for (int k = 0; k < 75; ++k) {  // 15 s, about 4 m along the loop
    const double t0 = period * k;
    const LaserScan scan = mcltest::simulate_scan(boxes, mcltest::truth_at, t0, {}, rng);
    const Pose2D start = odometry.at(mcltest::truth_at, t0), end = odometry.at(mcltest::truth_at, t0 + period);
    const EstimatorStep step = loc.add_scan(scan, start, end);
    ASSERT_NE(step.quality, nullptr);
    updates += step.quality->updated ? 1 : 0;
    EXPECT_FALSE(step.map_changed);
    estimate = step.pose;
  }
  EXPECT_GT(updates, 60);
  const Pose2D truth = mcltest::truth_at(75 * period);
  EXPECT_LT(distance(estimate, truth), 0.1);
  EXPECT_LT(std::fabs(angle_diff(estimate.theta, truth.theta)), 0.05);
  ASSERT_NE(loc.particles(), nullptr);
  EXPECT_FALSE(loc.particles()->empty());
  EXPECT_FALSE(loc.filter_quality()->lost);
}

TEST(Localizer, AMapWithoutObstaclesIsRefused) {
  EXPECT_THROW(Localizer(localization_params(), OccupancyGrid(GridGeometry{0, 0, 0.05, 20, 20})),
               std::invalid_argument);
}
