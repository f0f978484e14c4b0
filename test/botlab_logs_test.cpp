// The real botlab logs (../shared/botlab/logs) read cleanly: every event of a known channel decodes as
// its type, the scans convert with the beam counts DATA.md gives, and log_info prints their channels.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <map>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "test_process.hpp"

using namespace botlab;
using namespace botlab_test;

namespace {

struct LogCase {
  const char* file;
  int64_t scans;
  double mean_beams;
};
const LogCase kDriveSquare{"botlab/logs/sweep_drive_square_10mx10m_5cm.log", 125, 209};
const LogCase kOffcenter{"botlab/logs/mapping_convex_10mx10m_5cm_offcenter.log", 269, 294};

void check_log(const LogCase& c) {
  const std::string path = shared_path(c.file);
  if (!file_exists(path)) GTEST_SKIP() << path << " not present";
  LogReader r(path);
  std::vector<std::string> warnings;
  r.set_warning_sink([&](const std::string& w) { warnings.push_back(w); });
  int64_t scans = 0, beams = 0, bad = 0, odom = 0, truth = 0, short_spans = 0;
  ScanImportParams params;
  r.on<lidar_t>("LIDAR", [&](const lidar_t& m, int64_t) {
    LaserScan s;
    std::string err;
    if (!scan_from_msg(m, params, &s, &err)) {
      ++bad;
      return;
    }
    ++scans;
    beams += static_cast<int64_t>(s.size());
    // Times were respread over the scan period (the driver stamps a revolution at once, within 0.2 to
    // 3.5 ms; ScanImportParams::min_time_span_s is 5 ms).
    short_spans += s.end_utime() - s.start_utime() < 150000;
    EXPECT_TRUE(std::is_sorted(s.times.begin(), s.times.end()));
  });
  r.on<odometry_t>("ODOMETRY", [&](const odometry_t&, int64_t) { ++odom; });
  r.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t&, int64_t) { ++truth; });
  const LogReadStats& st = r.run();
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_FALSE(st.truncated);
  EXPECT_EQ(st.wrong_type, 0);
  EXPECT_EQ(st.undecodable, 0);
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(scans, c.scans);
  EXPECT_EQ(short_spans, 0);
  ASSERT_GT(scans, 0);
  EXPECT_NEAR(static_cast<double>(beams) / scans, c.mean_beams, 2.0);
  EXPECT_GT(odom, 500);
  EXPECT_GT(truth, 1000);
}

}  // namespace

TEST(BotlabLogs, DriveSquareReadsCleanlyAndItsScansDecode) { check_log(kDriveSquare); }
TEST(BotlabLogs, OffcenterReadsCleanlyAndItsScansDecode) { check_log(kOffcenter); }

TEST(BotlabLogs, LogInfoPrintsTheirChannels) {
  for (const LogCase& c : {kDriveSquare, kOffcenter}) {
    const std::string path = shared_path(c.file);
    if (!file_exists(path)) GTEST_SKIP() << path << " not present";
    const CommandResult r = run_command(bin_path("log_info") + " --check " + path);
    EXPECT_EQ(r.status, 0) << r.output;
    for (const char* ch : {"LIDAR", "ODOMETRY", "TRUE_POSE", "MBOT_ENCODERS", "MBOT_IMU", "SLAM_POSE"})
      EXPECT_NE(r.output.find(std::string("\n") + ch + " "), std::string::npos) << ch << "\n" << r.output;
    EXPECT_EQ(r.output.find("MISMATCH"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("LIDAR                  as lidar_t                ok: " + std::to_string(c.scans)),
              std::string::npos)
        << r.output;
  }
}

TEST(LogInfo, ReportsATruncatedLogAndAWrongTypeWithoutCrashing) {
  const std::string path = ::testing::TempDir() + "/log_info_trunc.log";
  {
    LogWriter w(path);
    pose_xyt_t p{};
    lidar_t l{};
    for (int i = 0; i < 20; ++i) w.write("TRUE_POSE", 1000000 + 100000 * i, p);
    w.write("ODOMETRY", 3000000, l);  // a lidar_t on the odometry channel
    w.write("TRUE_POSE", 3100000, p);
  }
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  ASSERT_EQ(::truncate(path.c_str(), st.st_size - 10), 0);  // cut inside the last event
  const CommandResult ok = run_command(bin_path("log_info") + " " + path);
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("TRUNCATED"), std::string::npos) << ok.output;
  const std::string full = ::testing::TempDir() + "/log_info_wrong.log";
  {
    LogWriter w(full);
    lidar_t l{};
    w.write("ODOMETRY", 1, l);
  }
  const CommandResult chk = run_command(bin_path("log_info") + " --check " + full);
  EXPECT_EQ(chk.status, 2) << chk.output;
  EXPECT_NE(chk.output.find("MISMATCH"), std::string::npos) << chk.output;
  // The channel flags name the channels: --odometry-channel moves the check elsewhere.
  const CommandResult moved = run_command(bin_path("log_info") + " --check --odometry-channel ODOM2 " + full);
  EXPECT_EQ(moved.status, 0) << moved.output;
  EXPECT_EQ(run_command(bin_path("log_info") + " /nonexistent.log").status, 1);
  EXPECT_EQ(run_command(bin_path("log_info") + " " + std::string(BOTLAB_SOURCE_DIR) + "/CMakeLists.txt").status, 1);
}

TEST(ShippedLogs, LogInfoPrintsTheirChannelsAndEveryMessageDecodes) {
  int seen = 0;
  for (const char* name : {"convex_10mx10m_5cm.log", "drive_square_10mx10m_5cm.log", "obstacle_10mx10m_5cm.log"}) {
    const std::string path = std::string(BOTLAB_DATA_DIR) + "/" + name;
    if (!file_exists(path)) continue;
    ++seen;
    const CommandResult r = run_command(bin_path("log_info") + " --check " + path);
    EXPECT_EQ(r.status, 0) << r.output;
    for (const char* ch : {"LIDAR", "ODOMETRY", "TRUE_POSE", "SLAM_POSE"})
      EXPECT_NE(r.output.find(std::string("\n") + ch + " "), std::string::npos) << name << ": " << ch << "\n" << r.output;
    EXPECT_EQ(r.output.find("TRUNCATED"), std::string::npos) << r.output;
  }
  if (seen == 0) GTEST_SKIP() << "no shipped logs in " << BOTLAB_DATA_DIR;
}
