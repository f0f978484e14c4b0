#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/angles.hpp"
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

TEST(ScanFromMsg, APartialTurnStampedAtOnceIsInstantaneous) {
  // A mirror scanner's 180 degrees (thetas decreasing, as a ROS LaserScan turned into the botlab's
  // clockwise convention), all beams stamped with utime: its sweep is not the interval between scans.
  lidar_t m = make_msg(181, 5000000, 0);
  for (int i = 0; i < 181; ++i) m.thetas[i] = static_cast<float>(kPi / 2 - kPi * i / 180);
  LaserScan s;
  ASSERT_TRUE(scan_from_msg(m, {}, &s, nullptr));
  for (int64_t t : s.times) EXPECT_EQ(t, 5000000);
  // The same beams over a full turn are a revolution, spread over the period.
  lidar_t full = make_msg(181, 5000000, 0);
  ASSERT_TRUE(scan_from_msg(full, {}, &s, nullptr));
  EXPECT_EQ(s.times.back(), 5200000);
  // A partial turn wrapping at +-pi is measured across the wrap.
  for (int i = 0; i < 181; ++i) m.thetas[i] = static_cast<float>(wrap_angle(kPi - 0.5 + 5.5 * i / 180));
  ASSERT_TRUE(scan_from_msg(m, {}, &s, nullptr));
  EXPECT_EQ(s.times.back(), 5200000);  // 5.5 rad: more than the 300-degree threshold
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

TEST(ScanFromMsg, RejectsAnyArrayLengthDisagreeingWithNumRanges) {
  for (int which = 0; which < 4; ++which) {
    for (int delta : {-1, 1}) {
      lidar_t m = make_msg(10, 1000000, 1000);
      std::vector<float>* f = which == 0 ? &m.ranges : which == 1 ? &m.thetas : which == 3 ? &m.intensities : nullptr;
      if (f != nullptr) f->resize(10 + delta);
      else m.times.resize(10 + delta);
      LaserScan s;
      std::string err;
      EXPECT_FALSE(scan_from_msg(m, {}, &s, &err)) << which << " " << delta;
      EXPECT_NE(err.find("num_ranges"), std::string::npos) << err;
    }
  }
  lidar_t fewer = make_msg(10, 1000000, 1000);
  fewer.num_ranges = 5;  // num_ranges smaller than the arrays
  EXPECT_FALSE(scan_from_msg(fewer, {}, nullptr, nullptr));
}

// Hostile beam times: whatever the message says, the beams get times within the scan's span around its
// utime (moved onto utime's clock or spread over the period), non-decreasing.
TEST(ScanFromMsg, BeamTimesOutsideTheScansSpanAreReplaced) {
  const int64_t utime = 1'700'000'000'000'000;
  ScanImportParams p;
  const int64_t period = static_cast<int64_t>(p.scan_period_s * 1e6);
  std::vector<std::vector<int64_t>> cases;
  cases.push_back(std::vector<int64_t>(50, 0));          // all zero
  cases.push_back(std::vector<int64_t>(50, utime));      // all at once
  std::vector<int64_t> v(50);
  for (int i = 0; i < 50; ++i) v[i] = utime + 4000 * i;
  v[49] = INT64_MAX;  // one beam in the far future
  cases.push_back(v);
  v[49] = utime + 4000 * 49;
  v[0] = INT64_MIN;  // one in the far past
  cases.push_back(v);
  for (int i = 0; i < 50; ++i) v[i] = utime - 4000 * i;  // backwards
  cases.push_back(v);
  for (int i = 0; i < 50; ++i) v[i] = 3'600'000'000 + 4000 * i;  // another clock
  cases.push_back(v);
  for (int i = 0; i < 50; ++i) v[i] = utime + 1'000'000 * i;  // spanning 49 s
  cases.push_back(v);
  for (std::size_t c = 0; c < cases.size(); ++c) {
    lidar_t m = make_msg(50, utime, 4000);
    m.times = cases[c];
    LaserScan s;
    ASSERT_TRUE(scan_from_msg(m, p, &s, nullptr)) << c;
    for (std::size_t i = 0; i < s.times.size(); ++i) {
      if (i > 0) {
        EXPECT_GE(s.times[i], s.times[i - 1]) << c << " beam " << i;
      }
      EXPECT_GE(s.times[i], utime - static_cast<int64_t>(1e6 * p.max_clock_offset_s)) << c << " beam " << i;
      EXPECT_LE(s.times[i], utime + static_cast<int64_t>(1e6 * p.max_clock_offset_s) + 4 * period) << c << " beam " << i;
    }
  }
}
