#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/lcm_convert.hpp"

using namespace botlab;

namespace {
lidar_t make_msg(int n, int64_t utime, int64_t step_us) {
  lidar_t m;
  m.utime = utime;
  m.num_ranges = n;
  for (int i = 0; i < n; ++i) {
    m.ranges.push_back(1.0f);
    m.thetas.push_back(static_cast<float>(2 * kPi * i / n));
    m.times.push_back(utime + i * step_us);
    m.intensities.push_back(0);
  }
  return m;
}
}  // namespace

TEST(ScanFromMsg, KeepsGoodTimesAndInvalidatesBadRanges) {
  lidar_t m = make_msg(100, 1000000, 2000);
  m.ranges[3] = std::numeric_limits<float>::quiet_NaN();
  m.ranges[4] = std::numeric_limits<float>::infinity();
  m.ranges[5] = 0.05f;
  m.ranges[6] = 0.0f;
  m.ranges[7] = 100.0f;
  LaserScan s;
  std::string err;
  ASSERT_TRUE(scan_from_msg(m, {}, &s, &err)) << err;
  EXPECT_EQ(s.times[99], 1000000 + 99 * 2000);
  for (int i = 3; i <= 7; ++i) EXPECT_EQ(s.ranges[i], 0.0f) << i;
  EXPECT_EQ(s.ranges[8], 1.0f);
}

TEST(ScanFromMsg, SpreadsTimesOfAScanStampedAtOnce) {
  lidar_t m = make_msg(209, 5000000, 1);  // real botlab driver: 209 beams within 0.2 ms
  LaserScan s;
  ASSERT_TRUE(scan_from_msg(m, {}, &s, nullptr));
  EXPECT_EQ(s.times.front(), 5000000);
  EXPECT_EQ(s.times.back(), 5200000);
  for (size_t i = 1; i < s.times.size(); ++i) EXPECT_GT(s.times[i], s.times[i - 1]);
}

TEST(ScanFromMsg, RejectsEmptyAndInconsistentMessages) {
  lidar_t m = make_msg(10, 0, 1000);
  m.num_ranges = 0;
  std::string err;
  EXPECT_FALSE(scan_from_msg(m, {}, nullptr, &err));
  EXPECT_NE(err.find("num_ranges"), std::string::npos);
  m.num_ranges = -3;
  EXPECT_FALSE(scan_from_msg(m, {}, nullptr, &err));
  m = make_msg(10, 0, 1000);
  m.num_ranges = 11;
  LaserScan s;
  EXPECT_FALSE(scan_from_msg(m, {}, &s, &err));
}

TEST(ScanFromMsg, RoundTripThroughMessage) {
  lidar_t m = make_msg(50, 123, 4000);
  LaserScan s;
  ASSERT_TRUE(scan_from_msg(m, {}, &s, nullptr));
  const lidar_t back = scan_to_msg(s);
  EXPECT_EQ(back.ranges, m.ranges);
  EXPECT_EQ(back.thetas, m.thetas);
  EXPECT_EQ(back.times, m.times);
}
