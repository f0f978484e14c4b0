// The real botlab logs (../shared/botlab/logs) read cleanly: every event of a known channel decodes as
// its type, the scans convert with the beam counts DATA.md gives, and log_info prints their channels.
// The real drive-square log against its motion capture: how its scans are stamped,
// how late its TRUE_POSE is (measured from the motion, independently of any estimator),
// and localization on the course map and full SLAM from scratch against it, plain and corrected.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <map>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/mbot_imu_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "common/tum.hpp"
#include "slam/map_file.hpp"
#include "slam/slam_offline.hpp"
#include "slam/trajectory_metrics.hpp"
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

namespace {

const char* kRealLog = "botlab/logs/sweep_drive_square_10mx10m_5cm.log";
const char* kCourseMap = "botlab/maps/drive_square_10mx10m_5cm.map";

// A log's receive latencies (event time - utime) of LIDAR and ODOMETRY, its truth, odometry and gyro.
struct RealLog {
  std::vector<int64_t> scan_latency, odom_latency;
  std::vector<TimedPose> truth, odom, gyro_heading;
};
RealLog read_real_log(const std::string& path) {
  RealLog r;
  LogReader reader(path);
  double th = 0;
  int64_t last_gyro = 0;
  reader.on<lidar_t>("LIDAR", [&](const lidar_t& m, int64_t e) { r.scan_latency.push_back(e - m.utime); });
  reader.on<odometry_t>("ODOMETRY", [&](const odometry_t& m, int64_t e) {
    r.odom_latency.push_back(e - m.utime);
    if (r.odom.empty() || m.utime > r.odom.back().utime) r.odom.push_back(timed_pose_from_msg(m));
  });
  reader.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t& m, int64_t) {
    if (r.truth.empty() || m.utime > r.truth.back().utime) r.truth.push_back(timed_pose_from_msg(m));
  });
  reader.on<mbot_imu_t>("MBOT_IMU", [&](const mbot_imu_t& m, int64_t) {
    if (last_gyro != 0 && m.utime > last_gyro) th += deg2rad(m.gyro[2]) * 1e-6 * static_cast<double>(m.utime - last_gyro);
    if (m.utime > last_gyro) r.gyro_heading.push_back({m.utime, {0.0, 0.0, wrap_angle(th)}}), last_gyro = m.utime;
  });
  reader.run();
  return r;
}

// slam_main's defaults on the real log (its --scan-start-offset auto detection included), in-process.
std::vector<TimedPose> run_real(SlamMode mode, const std::string& out, const std::string& map = "", double start = 2) {
  SlamParams p;
  p.mode = mode;
  p.particles_every_n_scans = 0;
  if (mode == SlamMode::kFullSlam) p.pf.num_particles = 300;  // slam_main's full-SLAM default
  // This lidar reads near walls long (SensorModelParams::behind_weight): full SLAM needs the tolerant
  // inside response of config/slam_main_mbot.yaml, not the simulator's symmetric default.
  if (mode == SlamMode::kFullSlam) p.pf.sensor.behind_weight = 0.1;
  if (!map.empty()) p.localization_map = load_map(map);
  const RealLog log = read_real_log(shared_path(kRealLog));
  const ScanStampCheck c = detect_scan_stamp(log.scan_latency, log.odom_latency, p.scan_import.scan_period_s);
  p.scan_import.start_offset_s = start != 2 ? start : (c.decided ? c.start_offset_s : 0.0);
  SlamRunOptions opt;
  opt.out_dir = out;
  opt.progress = false;
  opt.quiet = true;
  run_slam_offline(shared_path(kRealLog), opt, p);
  return read_tum(out + "/trajectory.tum");
}

// The errors of `est` against the truth as logged, at the measured lag, and re-stamped (at its lag).
struct RealErrors {
  ErrorStats plain, lagged, restamped, restamped_fit, followed, odom_followed;
};
RealErrors real_errors(const std::vector<TimedPose>& est) {
  const RealLog log = read_real_log(shared_path(kRealLog));
  RealErrors r;
  r.plain = trajectory_errors(est, log.truth).stats;
  TrajectoryErrorParams p;
  p.truth_time_offset_us = static_cast<int64_t>(std::llround(estimate_time_offset(log.odom, log.truth).offset_s * 1e6));
  r.lagged = trajectory_errors(est, log.truth, p).stats;
  const auto restamped = restamp_constant_rate(log.truth);
  p.truth_time_offset_us = static_cast<int64_t>(std::llround(estimate_time_offset(log.odom, restamped).offset_s * 1e6));
  r.restamped = trajectory_errors(est, restamped, p).stats;
  p.best_fit = true;
  r.restamped_fit = trajectory_errors(est, restamped, p).stats;
  // The lag followed in 3 s windows (onto the odometry's clock), the odometry scored on it too.
  const auto followed = follow_clock_drift(log.odom, restamped);
  TrajectoryErrorParams f;
  r.followed = trajectory_errors(est, followed, f).stats;
  std::vector<TimedPose> odom_at_est;
  for (const TimedPose& q : est) {
    Pose2D o;
    if (truth_at(log.odom, q.utime, f.max_truth_gap_us, &o)) odom_at_est.push_back({q.utime, o});
  }
  r.odom_followed = trajectory_errors(odom_at_est, followed, f).stats;
  std::printf("  plain mean %.2f RMSE %.2f cm | truth at the measured lag: mean %.2f RMSE %.2f cm | re-stamped: mean "
              "%.2f RMSE %.2f cm heading %.2f deg (best-fit RMSE %.2f cm) | lag followed: mean %.2f RMSE %.2f cm "
              "(odometry %.2f / %.2f)\n",
              100 * r.plain.mean_m, 100 * r.plain.rmse_m, 100 * r.lagged.mean_m, 100 * r.lagged.rmse_m,
              100 * r.restamped.mean_m, 100 * r.restamped.rmse_m, rad2deg(r.restamped.mean_heading_rad),
              100 * r.restamped_fit.rmse_m, 100 * r.followed.mean_m, 100 * r.followed.rmse_m,
              100 * r.odom_followed.mean_m, 100 * r.odom_followed.rmse_m);
  return r;
}

}  // namespace

TEST(ScanStamp, DecidedFromWhenScansArriveRelativeToTheOdometry) {
  // Scans published 5 ms after their utime, odometry 3 ms after its: stamped at the end.
  const std::vector<int64_t> odom(20, 3000), end(20, 5000), start(20, 205000), zero(20, 0);
  const ScanStampCheck e = detect_scan_stamp(end, odom, 0.2);
  EXPECT_TRUE(e.decided);
  EXPECT_EQ(e.start_offset_s, -1.0);
  const ScanStampCheck s = detect_scan_stamp(start, odom, 0.2);
  EXPECT_TRUE(s.decided);
  EXPECT_EQ(s.start_offset_s, 0.0);
  // Event time = utime (a simulator's or an importer's log): nothing to go by.
  EXPECT_FALSE(detect_scan_stamp(zero, zero, 0.2).decided);
  EXPECT_FALSE(detect_scan_stamp({}, odom, 0.2).decided);
}

TEST(BotlabLogs, RealScansAreStampedAtTheEndOfTheirRevolution) {
  for (const LogCase& c : {kDriveSquare, kOffcenter}) {
    const std::string path = shared_path(c.file);
    if (!file_exists(path)) GTEST_SKIP() << path << " not present";
    const RealLog log = read_real_log(path);
    const ScanStampCheck s = detect_scan_stamp(log.scan_latency, log.odom_latency, 0.2);
    EXPECT_TRUE(s.decided) << c.file;
    EXPECT_EQ(s.start_offset_s, -1.0) << c.file;
    std::printf("  %s: scans reach the log %.1f ms after the odometry at the least\n", c.file,
                1e3 * (s.scan_min_latency_s - s.odometry_min_latency_s));
  }
  // The simulator's logs (event time = utime; their beams carry their own times anyway): undecided.
  const std::string sim = std::string(BOTLAB_DATA_DIR) + "/drive_square_10mx10m_5cm.log";
  if (file_exists(sim)) {
    const RealLog log = read_real_log(sim);
    EXPECT_FALSE(detect_scan_stamp(log.scan_latency, log.odom_latency, 0.2).decided);
  }
}

TEST(BotlabLogs, MotionCaptureLagMeasuredFromTheMotion) {
  const std::string path = shared_path(kRealLog);
  if (!file_exists(path)) GTEST_SKIP() << path << " not present";
  const RealLog log = read_real_log(path);
  // As logged, TRUE_POSE lags the robot's clock by ~0.4 s on average, but its rates agree poorly at
  // any single offset (it is stamped on arrival after a bursty link: 2 ms apart within bursts).
  const TimeOffsetEstimate logged = estimate_time_offset(log.odom, log.truth);
  ASSERT_TRUE(logged.valid);
  EXPECT_GT(logged.offset_s, 0.3);
  EXPECT_LT(logged.offset_s, 0.55);
  EXPECT_GT(logged.yaw_rate_correlation, logged.yaw_rate_correlation_at_zero + 0.05);
  // Re-stamped at its constant frame rate the truth's yaw rate follows the odometry's closely.
  double period = 0;
  const auto restamped = restamp_constant_rate(log.truth, &period);
  EXPECT_NEAR(period, 0.0104, 0.0005);
  const TimeOffsetEstimate r = estimate_time_offset(log.odom, restamped);
  ASSERT_TRUE(r.valid);
  EXPECT_GT(r.yaw_rate_correlation, 0.85);
  EXPECT_GT(r.yaw_rate_correlation, logged.yaw_rate_correlation + 0.2);
  // The gyro, a clock reference that shares nothing with the wheels, finds nearly the same lag.
  TimeOffsetParams yaw_only;
  yaw_only.use_speed = false;
  const TimeOffsetEstimate g = estimate_time_offset(log.gyro_heading, restamped, yaw_only);
  ASSERT_TRUE(g.valid);
  EXPECT_NEAR(g.offset_s, r.offset_s, 0.12);
  EXPECT_GT(g.yaw_rate_correlation, 0.85);
  std::printf("  lag as logged %+.3f s (yaw-rate r %.3f -> %.3f); re-stamped at %.3f ms: %+.3f s (r %.3f; gyro "
              "%+.3f s, r %.3f)\n",
              logged.offset_s, logged.yaw_rate_correlation_at_zero, logged.yaw_rate_correlation, 1e3 * period,
              r.offset_s, r.yaw_rate_correlation, g.offset_s, g.yaw_rate_correlation);
}

TEST(BotlabLogs, RealLogLocalizesOnTheCourseMap) {
  if (!file_exists(shared_path(kRealLog)) || !file_exists(shared_path(kCourseMap))) GTEST_SKIP() << "no ../shared/botlab";
  const std::string dir = ::testing::TempDir() + "/real_loc";
  const RealErrors e = real_errors(run_real(SlamMode::kLocalizationOnly, dir, shared_path(kCourseMap)));
  // The localization target (mean <= 5 cm on this real log) is met against the truth read at its
  // measured lag and with its lag followed in windows; the truth as logged is stamped late and charges
  // that lag to the estimate, so it gets only looser bounds (the figures are in docs/results.md).
  EXPECT_LE(e.lagged.mean_m, 0.05);
  EXPECT_LE(e.followed.mean_m, 0.05);
  EXPECT_LT(e.restamped.mean_m, 0.062);
  EXPECT_LT(rad2deg(e.restamped.mean_heading_rad), 4.0);
  EXPECT_LT(e.plain.mean_m, 0.10);
  // The scans' end stamp matters: as if stamped at the start, the heading is off by twice as much.
  const RealErrors s = real_errors(run_real(SlamMode::kLocalizationOnly, dir + "_start", shared_path(kCourseMap), 0.0));
  EXPECT_GT(s.restamped.mean_heading_rad, e.restamped.mean_heading_rad + deg2rad(1.5));
  EXPECT_GT(s.lagged.mean_m, e.lagged.mean_m + 0.005);
}

TEST(BotlabLogs, RealLogFullSlamFromScratch) {
  if (!file_exists(shared_path(kRealLog))) GTEST_SKIP() << "no ../shared/botlab";
  const RealErrors e = real_errors(run_real(SlamMode::kFullSlam, ::testing::TempDir() + "/real_slam"));
  // The full-SLAM target (RMSE <= 5 cm) is met only against the truth with its lag followed in windows
  // (the motion capture's lag drifts); against the truth as logged, at a constant lag or re-stamped at a
  // constant rate the bounds are looser, and SLAM must still beat odometry on the same truth.
  EXPECT_LE(e.followed.rmse_m, 0.05);
  EXPECT_LT(e.followed.rmse_m, e.odom_followed.rmse_m - 0.01);
  EXPECT_LT(e.restamped.rmse_m, 0.07);
  EXPECT_LT(e.lagged.rmse_m, 0.07);
  EXPECT_LT(e.plain.rmse_m, 0.135);
}
