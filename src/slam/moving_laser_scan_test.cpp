#include <gtest/gtest.h>

#include "slam/moving_laser_scan.hpp"

using namespace botlab;

namespace {
LaserScan make_scan(int n, int64_t t0, int64_t t1) {
  LaserScan s;
  s.utime = t0;
  for (int i = 0; i < n; ++i) {
    s.ranges.push_back(1.0f);
    s.thetas.push_back(static_cast<float>(2 * kPi * i / n));
    s.times.push_back(t0 + (t1 - t0) * i / (n - 1));
  }
  return s;
}
}  // namespace

TEST(MovingLaserScan, StationaryRobotBeamsFromTheEndPose) {
  const LaserScan s = make_scan(4, 0, 200000);
  std::vector<ScanRay> rays;
  build_moving_scan(s, {1, 2, 0.3}, {1, 2, 0.3}, {}, &rays);
  ASSERT_EQ(rays.size(), 4u);
  for (const auto& r : rays) {
    EXPECT_NEAR(r.origin_x, 0, 1e-6);
    EXPECT_NEAR(r.origin_y, 0, 1e-6);
  }
  // Clockwise convention: thetas = pi/2 points to the robot's right (-y in its frame).
  EXPECT_NEAR(rays[1].cos_dir, 0, 1e-6);
  EXPECT_NEAR(rays[1].sin_dir, -1, 1e-6);
  const WorldRay w = place_ray(rays[0], {1, 2, kPi / 2});
  EXPECT_NEAR(w.x0, 1, 1e-9);
  EXPECT_NEAR(w.dx, 0, 1e-6);
  EXPECT_NEAR(w.dy, 1, 1e-6);
}

TEST(MovingLaserScan, BeamOriginsFollowTheMotionDuringTheScan) {
  // Driving +x at 1 m/s over a 0.2 s scan: the first beam starts 0.2 m behind the end pose.
  const LaserScan s = make_scan(5, 1000000, 1200000);
  std::vector<ScanRay> rays;
  build_moving_scan(s, {0, 0, 0}, {0.2, 0, 0}, {}, &rays);
  EXPECT_NEAR(rays.front().origin_x, -0.2, 1e-6);
  EXPECT_NEAR(rays[2].origin_x, -0.1, 1e-6);
  EXPECT_NEAR(rays.back().origin_x, 0.0, 1e-6);
}

TEST(MovingLaserScan, TurningSkewsBeamDirections) {
  // Turning +90 degrees during the scan: the first beam (theta 0) points 90 degrees clockwise of the end heading.
  const LaserScan s = make_scan(3, 0, 200000);
  std::vector<ScanRay> rays;
  build_moving_scan(s, {0, 0, 0}, {0, 0, kPi / 2}, {}, &rays);
  EXPECT_NEAR(rays[0].cos_dir, 0, 1e-6);
  EXPECT_NEAR(rays[0].sin_dir, -1, 1e-6);
}

TEST(MovingLaserScan, StrideSkipsBeams) {
  const LaserScan s = make_scan(10, 0, 1000);
  std::vector<ScanRay> rays;
  MovingScanParams p;
  p.beam_stride = 3;
  build_moving_scan(s, {}, {}, p, &rays);
  EXPECT_EQ(rays.size(), 4u);
}
