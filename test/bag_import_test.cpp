// bag2lcm on the raw Intel log as a ROS 1 bag (../shared/datasets/intel.orig.bag): the counts DATA.md
// gives (13,631 scans of 180 beams, 26,915 odometry), the clockwise convention and the stamps.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/odometry_t.hpp>

#include "common/angles.hpp"
#include "common/lcm_log.hpp"
#include "test_process.hpp"

using namespace botlab;
using namespace botlab_test;

TEST(BagImport, IntelBagCountsBeamsAndStamps) {
  const std::string in = shared_path("datasets/intel.orig.bag");
  if (!file_exists(in)) GTEST_SKIP() << in << " not present";
  const std::string out = ::testing::TempDir() + "/intel_bag.log";
  const CommandResult r = run_command(bin_path("bag2lcm") + " --quiet " + in + " " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  LogReader reader(out);
  std::set<int64_t> scan_utimes;
  int64_t scans = 0, odom = 0, wrong_beams = 0, stamp_mismatch = 0, last_scan = 0, backwards = 0;
  lidar_t first{};
  reader.on<lidar_t>("LIDAR", [&](const lidar_t& m, int64_t ts) {
    if (scans == 0) first = m;
    ++scans;
    scan_utimes.insert(m.utime);
    wrong_beams += m.num_ranges != 180;
    stamp_mismatch += ts != m.utime;
    backwards += m.utime < last_scan;
    last_scan = m.utime;
  });
  reader.on<odometry_t>("ODOMETRY", [&](const odometry_t& m, int64_t ts) {
    ++odom;
    stamp_mismatch += ts != m.utime;
  });
  const auto& st = reader.run();
  EXPECT_FALSE(st.truncated);
  EXPECT_EQ(scans, 13631);
  EXPECT_EQ(odom, 26915);
  EXPECT_EQ(wrong_beams, 0);
  EXPECT_EQ(stamp_mismatch, 0);
  EXPECT_EQ(backwards, 0);
  // angle_min -pi/2, increment pi/179: clockwise thetas from +pi/2 down to -pi/2.
  ASSERT_EQ(first.num_ranges, 180);
  EXPECT_NEAR(first.thetas[0], kPi / 2, 1e-5);
  EXPECT_NEAR(first.thetas[179], -kPi / 2, 1e-5);
  EXPECT_EQ(first.times[179], first.times[0]);  // the bag has no time_increment: stamped at once
  EXPECT_GT(first.utime, int64_t{900000000} * 1000000);  // the original 2000s stamps
  for (float v : first.ranges) EXPECT_TRUE(v == 0.0f || (v > 0.0f && v <= 80.0f));

  // The benchmark's relations name scans by their stamps: every one is a LIDAR utime.
  std::ifstream rel(shared_path("datasets/intel.relations"));
  if (!rel) return;
  int64_t stamps = 0, missing = 0;
  double t1, t2, x, y, z, roll, pitch, yaw;
  while (rel >> t1 >> t2 >> x >> y >> z >> roll >> pitch >> yaw) {
    for (double t : {t1, t2}) {
      ++stamps;
      missing += scan_utimes.count(std::llround(t * 1e6)) == 0;
    }
  }
  EXPECT_EQ(stamps, 2 * 2984);
  EXPECT_EQ(missing, 0);
}

TEST(BagImport, MissingBagIsAClearError) {
  const CommandResult r = run_command(bin_path("bag2lcm") + " /nonexistent.bag " + ::testing::TempDir() + "/x.log");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("/nonexistent.bag"), std::string::npos) << r.output;
}
