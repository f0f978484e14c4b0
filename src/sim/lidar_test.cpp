#include "sim/lidar.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/world_file.hpp"

using namespace botlab;

namespace {

LidarParams noiseless(int beams = 360) {
  LidarParams p;
  p.beams_per_rev = beams;
  p.range_sigma = 0;
  p.range_sigma_per_m = 0;
  p.dropout_probability = 0;
  return p;
}

// One complete scan from a robot whose pose follows `pose_at(t_seconds)`.
template <class F>
SimScan scan_with(const World& w, const LidarParams& p, F pose_at) {
  SpinningLidar lidar(p, 1000, 9);
  std::vector<SimScan> out;
  TimedPose a{0, pose_at(0.0)};
  for (int64_t t = 1000; out.empty() && t < 2'000'000; t += 1000) {
    const TimedPose b{t, pose_at(t * 1e-6)};
    lidar.advance(a, b, w, &out);
    a = b;
  }
  EXPECT_EQ(out.size(), 1u);
  return out.front();
}

}  // namespace

TEST(Lidar, ThetasAreClockwise) {
  // Only one wall, 1 m to the robot's right (-y): the beam at clockwise theta = pi/2 hits it at 1 m.
  const World w = parse_world_file("grid -3 -3 6 6\nwall -2.5 -1.025 2.5 -1.025\n", "t");
  const LaserScan s = scan_with(w, noiseless(360), [](double) { return Pose2D{0.0, 0.0, 0.0}; }).scan;
  ASSERT_EQ(s.size(), 360u);
  EXPECT_NEAR(s.thetas[90], M_PI / 2, 1e-6);
  EXPECT_NEAR(s.ranges[90], 1.0, 1e-5);     // along theta - pi/2: -y, the wall
  EXPECT_NEAR(s.ranges[270], 0.0, 1e-9);    // along +y: the far grid edge is open, no return
  EXPECT_NEAR(s.ranges[0], 0.0, 1e-9);
  // 30 degrees clockwise from the right: 1 / cos(30).
  EXPECT_NEAR(s.ranges[60], 1.0 / std::cos(M_PI / 6), 1e-5);
}

TEST(Lidar, TimesSpanOneRevolutionAndUtimeIsTheEnd) {
  const World w = parse_world_file("grid -3 -3 6 6\nloop -2 -2 2 -2 2 2 -2 2\n", "t");
  const SimScan s = scan_with(w, noiseless(300), [](double) { return Pose2D{}; });
  ASSERT_EQ(s.scan.times.size(), 300u);
  EXPECT_EQ(s.scan.utime, s.scan.times.back());
  EXPECT_EQ(s.true_end.utime, s.scan.utime);
  EXPECT_EQ(s.scan.times.front(), 1000);
  EXPECT_NEAR(static_cast<double>(s.scan.times.back() - s.scan.times.front()), 0.2e6 * 299 / 300, 1.0);
  for (std::size_t i = 1; i < 300; ++i) {
    EXPECT_GT(s.scan.times[i], s.scan.times[i - 1]);
    EXPECT_GT(s.scan.thetas[i], s.scan.thetas[i - 1]);
  }
}

TEST(Lidar, ScanIsSkewedWhileTurning) {
  // Square room; the robot turns at 2 rad/s during the scan. Every beam must equal a cast from the
  // pose at its own time, and the scan must differ from one taken standing at the end pose.
  const World w = parse_world_file("grid -3 -3 6 6\nloop -2 -1.5 2 -1.5 2 1.5 -2 1.5\n", "t");
  const double rate = 2.0;
  auto turning = [&](double t) { return Pose2D{0.2, 0.1, wrap_angle(rate * t)}; };
  const LidarParams p = noiseless(300);
  const SimScan moving = scan_with(w, p, turning);
  const double t_end = moving.scan.utime * 1e-6;
  const SimScan still = scan_with(w, p, [&](double) { return turning(t_end); });
  int differ = 0;
  for (std::size_t i = 0; i < moving.scan.size(); ++i) {
    const Pose2D at = turning(moving.scan.times[i] * 1e-6);
    const double a = at.theta - moving.scan.thetas[i];
    const double expect = w.cast_ray(at.x, at.y, std::cos(a), std::sin(a), p.max_range);
    ASSERT_NEAR(moving.scan.ranges[i], expect, 2e-3) << i;  // 1 ms pose steps in the test
    differ += std::abs(moving.scan.ranges[i] - still.scan.ranges[i]) > 0.05;
  }
  EXPECT_GT(differ, 100);
  EXPECT_NEAR(angle_diff(moving.true_end.pose.theta, moving.true_start.pose.theta), rate * 0.2 * 299 / 300, 1e-2);
}

TEST(Lidar, NoiseAndDropoutsHaveTheConfiguredStatistics) {
  const World w = parse_world_file("grid -3 -3 6 6\nloop -2.025 -2.025 2.025 -2.025 2.025 2.025 -2.025 2.025\n", "t");
  LidarParams p;
  p.beams_per_rev = 1;  // always straight ahead, 2 m to the wall face
  p.scan_rate_hz = 50;
  p.range_sigma = 0.02;
  p.range_sigma_per_m = 0.0;
  p.dropout_probability = 0.1;
  SpinningLidar lidar(p, 1, 4);
  std::vector<SimScan> out;
  lidar.advance({0, {}}, {400'000'000, {}}, w, &out);  // 20000 beams
  ASSERT_EQ(out.size(), 20000u);
  double sum = 0, sum2 = 0;
  int n = 0, drops = 0;
  for (const SimScan& s : out) {
    if (s.scan.ranges[0] == 0) {
      ++drops;
      continue;
    }
    sum += s.scan.ranges[0] - 2.0;
    sum2 += (s.scan.ranges[0] - 2.0) * (s.scan.ranges[0] - 2.0);
    ++n;
  }
  EXPECT_NEAR(drops / 20000.0, 0.1, 0.01);
  EXPECT_NEAR(sum / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.02, 0.002);
}
