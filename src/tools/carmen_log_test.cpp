#include "tools/carmen_log.hpp"

#include <gtest/gtest.h>

#include "tools/carmen_import.hpp"

using namespace botlab;

namespace {
std::string flaser(int n, const std::string& tail) {
  std::string s = "FLASER " + std::to_string(n);
  for (int i = 0; i < n; ++i) s += " " + std::to_string(1.0 + 0.5 * i);
  return s + " " + tail;
}
}  // namespace

TEST(CarmenLine, ParsesFlaserWithPosesTimeAndAngles) {
  const CarmenLine l = parse_carmen_line(flaser(4, "1.5 -2 0.25 1.4 -2.1 0.2 12.5 host 12.6"));
  ASSERT_EQ(l.kind, CarmenLineKind::kLaser) << l.error;
  ASSERT_EQ(l.laser.ranges.size(), 4u);
  EXPECT_FLOAT_EQ(l.laser.ranges[3], 2.5f);
  EXPECT_DOUBLE_EQ(l.laser.laser_pose.x, 1.5);
  EXPECT_DOUBLE_EQ(l.laser.laser_pose.theta, 0.25);
  EXPECT_DOUBLE_EQ(l.laser.odom_pose.y, -2.1);
  EXPECT_DOUBLE_EQ(l.laser.time, 12.5);
  EXPECT_DOUBLE_EQ(l.laser.start_angle, -kPi / 2);
  EXPECT_DOUBLE_EQ(l.laser.angular_resolution, kPi / 4);
}

TEST(CarmenLine, ParsesOdomAndRobotlaser1) {
  const CarmenLine o = parse_carmen_line("ODOM 1 2 0.5 0.3 0.1 0 7.25 pippo 7.3");
  ASSERT_EQ(o.kind, CarmenLineKind::kOdom) << o.error;
  EXPECT_DOUBLE_EQ(o.odom.pose.y, 2.0);
  EXPECT_DOUBLE_EQ(o.odom.time, 7.25);
  const CarmenLine r = parse_carmen_line(
      "ROBOTLASER1 0 -1.5 3.0 1.0 50 0.1 0 3 1 2 3 3 10 20 30 0.5 0.6 0.7 0.4 0.5 0.6 0 0 0.1 0.1 0 9.5 h 9.6");
  ASSERT_EQ(r.kind, CarmenLineKind::kLaser) << r.error;
  EXPECT_DOUBLE_EQ(r.laser.start_angle, -1.5);
  EXPECT_DOUBLE_EQ(r.laser.angular_resolution, 1.0);
  EXPECT_DOUBLE_EQ(r.laser.max_range, 50.0);
  ASSERT_EQ(r.laser.remissions.size(), 3u);
  EXPECT_FLOAT_EQ(r.laser.remissions[2], 30.0f);
  EXPECT_DOUBLE_EQ(r.laser.laser_pose.theta, 0.7);
  EXPECT_DOUBLE_EQ(r.laser.time, 9.5);
}

TEST(CarmenLine, ClassifiesIgnoredUnknownShortAndNonNumbers) {
  EXPECT_EQ(parse_carmen_line("# a comment").kind, CarmenLineKind::kIgnored);
  EXPECT_EQ(parse_carmen_line("").kind, CarmenLineKind::kIgnored);
  EXPECT_EQ(parse_carmen_line("PARAM robot_frontlaser_offset 0.0 nohost 0").kind, CarmenLineKind::kIgnored);
  EXPECT_EQ(parse_carmen_line("NEFF 15").kind, CarmenLineKind::kIgnored);
  const CarmenLine u = parse_carmen_line("FOO 1 2 3");
  EXPECT_EQ(u.kind, CarmenLineKind::kUnknown);
  EXPECT_EQ(u.name, "FOO");
  const CarmenLine s = parse_carmen_line("FLASER 180 1 2 3");
  EXPECT_EQ(s.kind, CarmenLineKind::kBad);
  EXPECT_NE(s.error.find("too short"), std::string::npos) << s.error;
  const CarmenLine nn = parse_carmen_line("ODOM 1 2 zero 0 0 0 7 h 7");
  EXPECT_EQ(nn.kind, CarmenLineKind::kBad);
  EXPECT_NE(nn.error.find("'zero'"), std::string::npos) << nn.error;
  EXPECT_NE(nn.error.find("field 4"), std::string::npos) << nn.error;
  EXPECT_EQ(parse_carmen_line("FLASER -3 1 2").kind, CarmenLineKind::kBad);
  EXPECT_EQ(parse_carmen_line("FLASER 2.5 1 2").kind, CarmenLineKind::kBad);
}

TEST(CarmenLaserToLidar, ThetasClockwiseNoReturnsAndSweepTimes) {
  CarmenLaser l;
  l.ranges = {1.0f, 0.0f, 90.0f, 2.0f};
  l.start_angle = -kPi / 2;
  l.angular_resolution = kPi / 4;
  const lidar_t m = carmen_laser_to_lidar(l, 1000000, 0.012, 80.0);
  ASSERT_EQ(m.num_ranges, 4);
  // CARMEN beam 0 points to the right (-90 deg counter-clockwise) = +90 deg clockwise.
  EXPECT_FLOAT_EQ(m.thetas[0], static_cast<float>(kPi / 2));
  EXPECT_FLOAT_EQ(m.thetas[2], 0.0f);
  EXPECT_FLOAT_EQ(m.thetas[3], static_cast<float>(-kPi / 4));
  EXPECT_FLOAT_EQ(m.ranges[0], 1.0f);
  EXPECT_EQ(m.ranges[1], 0.0f);
  EXPECT_EQ(m.ranges[2], 0.0f);  // beyond max range
  EXPECT_EQ(m.times.front(), 1000000);
  EXPECT_EQ(m.times.back(), 1012000);
  EXPECT_EQ(m.utime, 1000000);
}

TEST(CarmenLine, RejectsValuesNoFloatOrTimeHolds) {
  EXPECT_EQ(parse_carmen_line("ODOM 1e300 2 0 0 0 0 7 h 7").kind, CarmenLineKind::kBad);
  EXPECT_EQ(parse_carmen_line("ODOM inf 2 0 0 0 0 7 h 7").kind, CarmenLineKind::kBad);
  EXPECT_EQ(parse_carmen_line("ODOM 1 2 0 0 0 0 1e20 h 7").kind, CarmenLineKind::kBad);
  EXPECT_EQ(parse_carmen_line("ODOM 1 2 0 0 0 0 1e9 h 7").kind, CarmenLineKind::kOdom);
}
