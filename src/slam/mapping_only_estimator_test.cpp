// Mapping-only: scans mapped at the poses given, a growing map that starts around the first mapped pose.
#include <gtest/gtest.h>

#include "slam/mapping_only_estimator.hpp"

using namespace botlab;

namespace {
// n beams evenly around the robot at range r, all at time t (no motion within the scan).
LaserScan ring(int64_t t, int n, float r) {
  LaserScan s;
  s.utime = t;
  for (int i = 0; i < n; ++i) {
    s.ranges.push_back(r);
    s.thetas.push_back(static_cast<float>(2 * kPi * i / n));
    s.times.push_back(t);
  }
  return s;
}
}  // namespace

TEST(MappingOnlyEstimator, MapsAScanAtTheGivenPose) {
  SlamParams p;
  p.mode = SlamMode::kMappingOnly;
  p.map_grows = false;  // botlab's 10 m x 10 m around the origin
  MappingOnlyEstimator m(p);
  const Pose2D at{1.01, 0.0, 0.0};
  const EstimatorStep step = m.add_scan(ring(0, 8, 1.0f), at, at);
  EXPECT_TRUE(step.map_changed);
  EXPECT_DOUBLE_EQ(step.pose.x, 1.01);
  EXPECT_EQ(step.quality, nullptr);
  // The beam along +x ends at (2.01, 0).
  const GridGeometry& g = m.map().geometry();
  const CellIndex east = g.world_to_cell(2.01, 0.0);
  EXPECT_GT(m.map()(east.x, east.y), 0);
  const CellIndex between = g.world_to_cell(1.5, 0.0);
  EXPECT_LT(m.map()(between.x, between.y), 0);  // the ray's free space
  EXPECT_EQ(m.particles(), nullptr);
}

TEST(MappingOnlyEstimator, AScanWithoutReturnsIsNotMapped) {
  SlamParams p;
  p.mode = SlamMode::kMappingOnly;
  MappingOnlyEstimator m(p);
  const EstimatorStep step = m.add_scan(ring(0, 8, 0.0f), Pose2D{}, Pose2D{});
  EXPECT_FALSE(step.map_changed);
  for (int8_t v : m.map().cells()) ASSERT_EQ(v, 0);
}

TEST(MappingOnlyEstimator, AGrowingMapStartsAroundTheFirstMappedPose) {
  SlamParams p;
  p.mode = SlamMode::kMappingOnly;
  MappingOnlyEstimator m(p);
  const Pose2D far{100.0, 50.0, 0.0};
  m.add_scan(ring(0, 8, 0.0f), far, far);  // no return: the map stays where it was
  EXPECT_FALSE(m.map().geometry().contains(m.map().geometry().world_to_cell(far.x, far.y)));
  ASSERT_TRUE(m.add_scan(ring(1, 8, 1.0f), far, far).map_changed);
  const GridGeometry& g = m.map().geometry();
  EXPECT_TRUE(g.contains(g.world_to_cell(far.x, far.y)));
  EXPECT_FALSE(g.contains(g.world_to_cell(0.0, 0.0))) << "whole blocks around the pose, not a box from the origin";
}
