// CARMEN logs whose timestamps repeat (printed with six significant digits): every scan is kept, in file
// order, spread in time between the surrounding distinct stamps.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "tools/carmen_import.hpp"

using namespace botlab;

namespace {

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/" + name; }

// A FLASER line of 3 beams with laser pose x (odometry x + 10) and timestamp text `t` (as the log prints it).
std::string flaser(const std::string& t, double x) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "FLASER 3 1.0 2.0 3.0 %.2f 0 0 %.2f 0 0 %s host %s", x, x + 10.0, t.c_str(),
                t.c_str());
  return buf;
}

struct Event {
  std::string channel;
  int64_t event_utime = 0, utime = 0;
  double x = 0.0;
};

std::vector<Event> read_events(const std::string& path) {
  std::vector<Event> out;
  LogReader reader(path);
  reader.on<lidar_t>("LIDAR", [&](const lidar_t& m, int64_t ev) { out.push_back({"LIDAR", ev, m.utime, 0.0}); });
  reader.on<odometry_t>("ODOMETRY", [&](const odometry_t& m, int64_t ev) {
    out.push_back({"ODOMETRY", ev, m.utime, m.x});
  });
  reader.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t& m, int64_t ev) {
    out.push_back({"TRUE_POSE", ev, m.utime, m.x});
  });
  reader.run();
  return out;
}

std::vector<Event> only(const std::vector<Event>& all, const std::string& channel) {
  std::vector<Event> out;
  for (const Event& e : all)
    if (e.channel == channel) out.push_back(e);
  return out;
}

}  // namespace

TEST(CarmenStamps, ScansSharingAStampAreKeptInFileOrderAndSpreadBetweenTheDistinctStamps) {
  // Five scans printed at 123456 s, four at 123457, three at 123458 (the end of the log), and one that
  // really goes back in time.
  std::vector<std::string> lines{"# six significant digits"};
  double x = 0.0;
  const std::vector<std::pair<std::string, int>> groups{{"123456", 5}, {"123457", 4}, {"123458", 3}};
  for (const auto& [t, n] : groups)
    for (int i = 0; i < n; ++i, x += 0.1) {
      lines.push_back(flaser(t, x));
      if (t == "123457" && i == 1) lines.push_back(flaser("123455", 99.0));  // backwards: skipped
    }
  const std::string path = temp_path("carmen_stamps.log");
  CarmenImportStats st;
  {
    LogWriter w(path);
    CarmenImporter imp({}, w);
    for (std::size_t i = 0; i < lines.size(); ++i) imp.add_line(lines[i], "s.clf:" + std::to_string(i + 1));
    imp.finish();
    st = imp.stats();
  }
  EXPECT_EQ(st.scans, 12);
  EXPECT_EQ(st.scans_restamped, 4 + 3 + 2);
  EXPECT_EQ(st.scans_out_of_order, 1);
  int shared_warnings = 0;
  for (const std::string& w : st.warnings)
    shared_warnings += w.find("repeats the previous scan's") != std::string::npos;
  EXPECT_EQ(shared_warnings, 1);  // said once

  const std::vector<Event> all = read_events(path);
  for (std::size_t i = 1; i < all.size(); ++i) ASSERT_GE(all[i].event_utime, all[i - 1].event_utime) << i;
  const std::vector<Event> scans = only(all, "LIDAR"), truth = only(all, "TRUE_POSE"), odom = only(all, "ODOMETRY");
  ASSERT_EQ(scans.size(), 12u);
  ASSERT_EQ(truth.size(), 12u);
  ASSERT_EQ(odom.size(), 12u);
  // 1 s / 5 scans, 1 s / 4 scans, and the last group at the interval of the one before.
  const std::vector<int64_t> expected{123456000000, 123456200000, 123456400000, 123456600000, 123456800000,
                                      123457000000, 123457250000, 123457500000, 123457750000,
                                      123458000000, 123458250000, 123458500000};
  for (std::size_t i = 0; i < scans.size(); ++i) {
    EXPECT_EQ(scans[i].utime, expected[i]) << i;
    EXPECT_EQ(scans[i].event_utime, expected[i]) << i;
    EXPECT_EQ(truth[i].utime, expected[i]) << i;
    EXPECT_NEAR(truth[i].x, 0.1 * static_cast<double>(i), 1e-5) << "file order, scan " << i;
    EXPECT_NEAR(odom[i].x, 10.0 + 0.1 * static_cast<double>(i), 1e-5) << i;
  }
  EXPECT_EQ(st.first_utime, expected.front());
  EXPECT_EQ(st.last_utime, expected.back());
}

TEST(CarmenStamps, OdomLinesBetweenHeldScansStayInTimeOrder) {
  CarmenImportOptions o;
  o.odometry_source = CarmenOdometrySource::kOdomLines;
  const std::string path = temp_path("carmen_stamps_odom.log");
  {
    LogWriter w(path);
    CarmenImporter imp(o, w);
    imp.add_line(flaser("10", 0.0), "f:1");
    imp.add_line("ODOM 1 0 0 0 0 0 10.5 h 10.5", "f:2");
    imp.add_line(flaser("10", 0.1), "f:3");  // shares 10 s: placed at 10.5 s, with the ODOM before it
    imp.add_line("ODOM 2 0 0 0 0 0 10.7 h 10.7", "f:4");
    imp.add_line(flaser("11", 0.2), "f:5");
    EXPECT_EQ(imp.stats().odometry, 2);
    imp.finish();
  }
  const std::vector<Event> all = read_events(path);
  for (std::size_t i = 1; i < all.size(); ++i) ASSERT_GE(all[i].event_utime, all[i - 1].event_utime) << i;
  const std::vector<Event> scans = only(all, "LIDAR"), odom = only(all, "ODOMETRY");
  ASSERT_EQ(scans.size(), 3u);
  ASSERT_EQ(odom.size(), 2u);
  EXPECT_EQ(scans[1].utime, 10500000);
  EXPECT_EQ(odom[0].utime, 10500000);
  EXPECT_EQ(scans[2].utime, 11000000);
}

TEST(CarmenStamps, ALogOfOneStampUsesTheNominalPeriod) {
  CarmenImportOptions o;
  o.duplicate_stamp_period_s = 0.2;
  const std::string path = temp_path("carmen_stamps_one.log");
  CarmenImportStats st;
  {
    LogWriter w(path);
    CarmenImporter imp(o, w);
    for (int i = 0; i < 4; ++i) imp.add_line(flaser("5", 0.1 * i), "f");
    // The destructor writes the held scans when finish() is not called.
    st = imp.stats();
  }
  EXPECT_EQ(st.scans, 4);
  EXPECT_EQ(st.scans_restamped, 3);
  const std::vector<Event> scans = only(read_events(path), "LIDAR");
  ASSERT_EQ(scans.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(scans[i].utime, 5000000 + i * 200000) << i;
}
