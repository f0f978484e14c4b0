// explore_score on a log made here, whose scans, paths, stamps and SLAM errors are known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <lcmtypes/exploration_status_t.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>
#include <nlohmann/json.hpp>

#include "common/lcm_log.hpp"
#include "slam/map_file.hpp"
#include "slam/occupancy_grid_msg.hpp"
#include "test_files.hpp"
#include "test_process.hpp"

using namespace botlab;

namespace {

pose_xyt_t pose(int64_t utime, double x, double y) {
  pose_xyt_t p{};
  p.utime = utime;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  return p;
}

constexpr int64_t kSimStart = 1000000;     // the messages' (simulated) clock
constexpr int64_t kLogStart = 50000000;    // the logger's clock
constexpr int64_t kStepUs = 100000;        // simulated time between true poses
constexpr int64_t kLoggedStepUs = 50000;   // logger time between them: the run went at twice real time
constexpr int kTruePoses = 41;             // 4 s of simulated time

struct LoggedRun {
  int scans = 0, paths = 0;
  double mid_error = 0, final_error = 0;
};

// The robot drives along x; SLAM estimates every 10th pose, off in y by `mid_error` halfway (between two
// true poses, so the truth is interpolated there) and by `final_error` at the last one.
void write_run(const std::string& log_path, const LoggedRun& run) {
  LogWriter w(log_path);
  OccupancyGrid map(GridGeometry{-1.0, -1.0, 0.1, 20, 20});
  for (auto& c : map.cells()) c = -50;
  exploration_status_t init{};
  init.utime = kSimStart;
  init.status = exploration_status_t::STATUS_IN_PROGRESS;
  w.write("EXPLORATION_STATUS", kLogStart, init);
  for (int k = 0; k < kTruePoses; ++k) {
    const int64_t t = kSimStart + k * kStepUs, logged = kLogStart + k * kLoggedStepUs;
    w.write("TRUE_POSE", logged, pose(t, 0.01 * k, 0.0));
    if (k < run.scans) {
      lidar_t scan{};
      scan.utime = t;
      scan.num_ranges = 1;
      scan.ranges = {1.0f};
      scan.thetas = {0.0f};
      scan.times = {t};
      scan.intensities = {0.0f};
      w.write("LIDAR", logged, scan);
    }
    if (k < run.paths) {
      robot_path_t path{};
      path.utime = t;
      w.write("CONTROLLER_PATH", logged, path);
    }
    if (k == 20) {  // halfway between poses 20 and 21: truth x = 0.205
      w.write("SLAM_POSE", logged, pose(t + kStepUs / 2, 0.205, run.mid_error));
    } else if (k % 10 == 0) {
      w.write("SLAM_POSE", logged, pose(t, 0.01 * k, k == kTruePoses - 1 ? run.final_error : 0.0));
    }
  }
  w.write("SLAM_MAP", kLogStart + kTruePoses * kLoggedStepUs, grid_to_msg(map, kSimStart + kTruePoses * kStepUs));
  exploration_status_t done{};
  done.utime = kSimStart + (kTruePoses - 1) * kStepUs;
  done.status = exploration_status_t::STATUS_COMPLETE;
  w.write("EXPLORATION_STATUS", kLogStart + kTruePoses * kLoggedStepUs, done);
  save_map(log_path + ".truth.map", map);
}

nlohmann::json score(const std::string& dir, const LoggedRun& run) {
  const std::string log = dir + "/run.log", json = dir + "/result.json";
  write_run(log, run);
  botlab_test::ChildProcess p({botlab_test::bin_path("explore_score"), log, log + ".truth.map", "--json", json}, {},
                              dir + "/score.txt");
  EXPECT_EQ(p.wait_for(std::chrono::seconds(20)), 0) << botlab_test::read_file(dir + "/score.txt");
  return nlohmann::json::parse(botlab_test::read_file(json));
}

}  // namespace

TEST(ExploreScore, CountsScansAndPathsAndMeasuresWallTimeFromTheLoggerStamps) {
  const std::string dir = botlab_test::fresh_dir("explore_score/counts");
  const nlohmann::json j = score(dir, LoggedRun{.scans = 17, .paths = 3, .mid_error = 0.0, .final_error = 0.0});
  EXPECT_EQ(j["scans"], 17);
  EXPECT_EQ(j["paths"], 3);
  EXPECT_NEAR(j["sim_time_s"].get<double>(), (kTruePoses - 1) * kStepUs * 1e-6, 1e-9);
  EXPECT_NEAR(j["wall_time_s"].get<double>(), (kTruePoses - 1) * kLoggedStepUs * 1e-6, 1e-9);
  EXPECT_NEAR(j["real_time_factor"].get<double>(), double(kStepUs) / double(kLoggedStepUs), 1e-9);
  EXPECT_TRUE(j["completed"].get<bool>());
}

TEST(ExploreScore, MaxPoseErrorIsOverEveryEstimateAndIncludesTheFinalOne) {
  const std::string dir = botlab_test::fresh_dir("explore_score/errors");
  // The largest error at the end: the max is the final error.
  nlohmann::json j = score(dir, LoggedRun{.scans = 1, .paths = 1, .mid_error = 0.1, .final_error = 0.3});
  EXPECT_NEAR(j["final_pose_error_m"].get<double>(), 0.3, 1e-6);
  EXPECT_NEAR(j["max_pose_error_m"].get<double>(), 0.3, 1e-6);
  // The largest error halfway, against the truth interpolated between two poses: the max is that one.
  j = score(dir, LoggedRun{.scans = 1, .paths = 1, .mid_error = 0.2, .final_error = 0.05});
  EXPECT_NEAR(j["final_pose_error_m"].get<double>(), 0.05, 1e-6);
  EXPECT_NEAR(j["max_pose_error_m"].get<double>(), 0.2, 1e-6);
  EXPECT_GE(j["max_pose_error_m"].get<double>(), j["final_pose_error_m"].get<double>());
}
