// The CARMEN import of the Intel Research Lab log (../shared/datasets/intel-corrected.log.gz): the
// counts DATA.md gives, one scan decoded with the botlab convention, and graph SLAM on the import with
// synthetic odometry noise beating that odometry.
#include <gtest/gtest.h>

#include <cmath>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "common/time_utils.hpp"
#include "common/tum.hpp"
#include "slam/trajectory_metrics.hpp"
#include "test_process.hpp"

using namespace botlab;
using namespace botlab_test;

namespace {
struct Imported {
  std::vector<LaserScan> scans;
  std::vector<TimedPose> truth, slam, odom;
};
Imported read_import(const std::string& path) {
  Imported im;
  LogReader r(path);
  ScanImportParams params;
  params.max_range_m = 80.0;
  r.on<lidar_t>("LIDAR", [&](const lidar_t& m, int64_t ts) {
    EXPECT_EQ(ts, m.utime);
    LaserScan s;
    std::string err;
    ASSERT_TRUE(scan_from_msg(m, params, &s, &err)) << err;
    im.scans.push_back(s);
  });
  r.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t& m, int64_t) { im.truth.push_back(timed_pose_from_msg(m)); });
  r.on<pose_xyt_t>("SLAM_POSE", [&](const pose_xyt_t& m, int64_t) { im.slam.push_back(timed_pose_from_msg(m)); });
  r.on<odometry_t>("ODOMETRY", [&](const odometry_t& m, int64_t) { im.odom.push_back(timed_pose_from_msg(m)); });
  EXPECT_FALSE(r.run().truncated);
  return im;
}
}  // namespace

TEST(CarmenIntel, ImportCountsAndOneDecodedScan) {
  const std::string in = shared_path("datasets/intel-corrected.log.gz");
  if (!file_exists(in)) GTEST_SKIP() << in << " not present";
  const std::string out = ::testing::TempDir() + "/intel_import.log";
  const CommandResult r = run_command(bin_path("carmen2lcm") + " " + in + " " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const Imported im = read_import(out);
  // 910 FLASER lines; 4 are stamped before the scan preceding them and are skipped.
  EXPECT_GE(im.scans.size(), 900u);
  EXPECT_LE(im.scans.size(), 910u);
  EXPECT_EQ(im.truth.size(), im.scans.size());
  EXPECT_EQ(im.slam.size(), im.scans.size());
  EXPECT_EQ(im.odom.size(), im.scans.size());
  for (const LaserScan& s : im.scans) ASSERT_EQ(s.size(), 180u);

  // The first scan (line 175 of the log): 1.09 m first, beam 0 CARMEN -90 deg (to the right) is
  // botlab theta +pi/2 (clockwise), beam 90 straight ahead, beam 179 at +89 deg CCW = -89 deg.
  const LaserScan& s = im.scans.front();
  EXPECT_EQ(s.utime, 32906800);
  EXPECT_FLOAT_EQ(s.ranges[0], 1.09f);
  EXPECT_FLOAT_EQ(s.ranges[1], 1.08f);
  EXPECT_NEAR(s.thetas[0], kPi / 2, 1e-6);
  EXPECT_NEAR(s.thetas[90], 0.0, 1e-6);
  EXPECT_NEAR(s.thetas[179], -deg2rad(89.0), 1e-6);
  EXPECT_EQ(s.end_utime(), s.start_utime());  // half a turn stamped at once: instantaneous
  EXPECT_NEAR(im.truth.front().pose.x, 0.600266, 1e-5);
  EXPECT_NEAR(im.truth.front().pose.y, -0.0320327, 1e-5);
  EXPECT_NEAR(im.truth.front().pose.theta, -0.354665, 1e-5);
  // Corrected poses: about 0.55 m between scans (DATA.md).
  double path = 0;
  for (size_t i = 1; i < im.truth.size(); ++i) path += distance(im.truth[i - 1].pose, im.truth[i].pose);
  EXPECT_NEAR(path / (im.truth.size() - 1), 0.55, 0.1);
}

TEST(CarmenIntel, SyntheticOdometryIsSeededAndDrifts) {
  const std::string in = shared_path("datasets/intel-corrected.log.gz");
  if (!file_exists(in)) GTEST_SKIP() << in << " not present";
  const std::string a = ::testing::TempDir() + "/intel_odom_a.log", b = ::testing::TempDir() + "/intel_odom_b.log";
  const std::string flags = " --odometry-noise 0.01,0.001,0.01,0.001 --seed 4";
  ASSERT_EQ(run_command(bin_path("carmen2lcm") + " " + in + " " + a + flags).status, 0);
  ASSERT_EQ(run_command(bin_path("carmen2lcm") + " " + in + " " + b + flags).status, 0);
  EXPECT_EQ(run_command("cmp -s " + a + " " + b).status, 0) << "same seed, different logs";
  const Imported im = read_import(a);
  ASSERT_EQ(im.odom.size(), im.truth.size());
  const double end_error = distance(im.odom.back().pose, im.truth.back().pose);
  EXPECT_GT(end_error, 1.0);  // 500 m of driving with noise and drift
  EXPECT_NEAR(distance(im.odom.front().pose, im.truth.front().pose), 0.0, 1e-6);
  // log2tum exports it.
  const std::string tum = ::testing::TempDir() + "/intel_odom.tum";
  ASSERT_EQ(run_command(bin_path("log2tum") + " " + a + " --channel ODOMETRY " + tum).status, 0);
  EXPECT_EQ(read_tum(tum).size(), im.odom.size());
}

TEST(Carmen2lcm, ReportsBadLinesWithFileAndLine) {
  const std::string in = ::testing::TempDir() + "/bad_carmen.log", out = ::testing::TempDir() + "/bad_carmen.lcm";
  std::FILE* f = std::fopen(in.c_str(), "w");
  std::fprintf(f, "# comment\nFLASER 2 1.0 1.5 0 0 0 0 0 0 1.0 h 1.0\nBOGUS 1 2\nFLASER 2 1.0 x 0 0 0 0 0 0 2.0 h 2.0\n"
                  "FLASER 2 1.0 1.5 0.1 0 0 0 0 0 3.0 h 3.0\nODOM 1 2\n");
  std::fclose(f);
  const CommandResult r = run_command(bin_path("carmen2lcm") + " " + in + " " + out);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(in + ":3: unknown line 'BOGUS'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(in + ":4: FLASER: range (field 4) is not a number: 'x'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(in + ":6: ODOM: line too short"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("LIDAR: 2 scans"), std::string::npos) << r.output;
  EXPECT_EQ(run_command(bin_path("carmen2lcm") + " --strict " + in + " " + out).status, 1);
  EXPECT_EQ(run_command(bin_path("carmen2lcm") + " /nonexistent.log.gz " + out).status, 1);
  EXPECT_EQ(run_command(bin_path("carmen2lcm") + " --odometry-noise 1,2 " + in + " " + out).status, 1);
}

// "The Intel import run completes and beats odometry": the import with low synthetic odometry noise
// (scripts/intel_noise_benchmark.sh's "low" level, seed 1), slam_main's full SLAM with the
// scan-matching front end over its first 300 scans (a third of the log, with loops), its final
// optimised trajectory scored like slam_eval (start aligned) against the corrected poses. The target:
// RMSE at least 5x smaller than odometry's.
TEST(CarmenIntel, ScanMatchSlamOnNoisyImportBeatsOdometry) {
  const std::string in = shared_path("datasets/intel-corrected.log.gz");
  if (!file_exists(in)) GTEST_SKIP() << in << " not present";
  const std::string log = ::testing::TempDir() + "/intel_noisy.log", out = ::testing::TempDir() + "/intel_graph";
  ASSERT_EQ(run_command(bin_path("carmen2lcm") + " --odometry-noise 0.01,0.01,0.01,0.01 --seed 1 " + in + " " + log).status, 0);
  const CommandResult r =
      run_command(bin_path("slam_main") + " --log " + log + " --out " + out +
                  " --max-scans 300 --set slam.front_end=scan_match"
                  " --set map.every_n_scans=0 --no-progress");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("300 scans"), std::string::npos) << r.output;
  const std::vector<TimedPose> est = read_tum(out + "/trajectory_optimized.tum");
  ASSERT_EQ(est.size(), 300u);
  const Imported im = read_import(log);
  const TrajectoryErrors slam = trajectory_errors(est, im.truth);
  std::vector<TimedPose> odom_at_scans(im.odom.begin(), im.odom.begin() + 300);  // odometry is stamped per scan
  const TrajectoryErrors odom = trajectory_errors(odom_at_scans, im.truth);
  ASSERT_EQ(slam.stats.count, 300);
  ASSERT_EQ(odom.stats.count, 300);
  EXPECT_GT(odom.stats.rmse_m, 5.0);  // the noise is real: metres of drift in 300 scans
  EXPECT_LT(5.0 * slam.stats.rmse_m, odom.stats.rmse_m)
      << "graph SLAM RMSE " << slam.stats.rmse_m << " m, odometry " << odom.stats.rmse_m << " m";
  // The outputs slam_eval reads, as slam_main writes them.
  EXPECT_TRUE(file_exists(out + "/truth.tum"));
  EXPECT_TRUE(file_exists(out + "/map.map"));
  EXPECT_TRUE(file_exists(out + "/summary.json"));
}
