// Offline mapping runs of slam_main's orchestration on the shipped logs (data/) and the real Mbot log
// (../shared/botlab/logs), against their ground-truth maps.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/lcm_log.hpp"
#include "slam/map_file.hpp"
#include "slam/map_metrics.hpp"
#include "slam/slam_offline.hpp"

using namespace botlab;
namespace fs = std::filesystem;

namespace {
OfflineResult map_log(const std::string& log, const std::string& out_dir) {
  SlamRunOptions opt;
  opt.pose_channel = "TRUE_POSE";
  opt.out_dir = out_dir;
  opt.quiet = true;
  return run_slam_offline(log, opt, SlamParams{});
}
}  // namespace

// Each shipped simulator log, mapped with its true poses, against the world's ground-truth map.
TEST(SlamMappingOffline, ShippedLogsReachTheTargetCorrelation) {
  int found = 0;
  for (const char* name : {"convex_10mx10m_5cm", "drive_square_10mx10m_5cm", "obstacle_10mx10m_5cm"}) {
    const std::string log = std::string(BOTLAB_DATA_DIR) + "/" + name + ".log";
    const std::string truth = std::string(BOTLAB_DATA_DIR) + "/" + name + ".map";
    if (!fs::exists(log) || !fs::exists(truth)) continue;
    ++found;
    const OfflineResult r = map_log(log, ::testing::TempDir() + "/offline_" + name);
    const MapComparison c = compare_maps(r.map, load_map(truth));
    EXPECT_GE(c.correlation, 0.90) << name;
    EXPECT_GT(r.stats.scans_processed, 10) << name;
    EXPECT_EQ(r.stats.scans_without_pose, 0) << name;
    std::printf("%s: correlation %.4f, coverage %.4f, disagreement %.4f, %lld scans\n", name, c.correlation,
                c.coverage, c.disagreement_share, static_cast<long long>(r.stats.scans_processed));
  }
  if (found == 0) GTEST_SKIP() << "no data/*_10mx10m_5cm.log with its .map yet (the simulator's logs)";
}

// The real drive-square log with its motion-capture TRUE_POSE, against the course's map of the arena.
TEST(SlamMappingOffline, RealDriveSquareLogAgainstTheCourseMap) {
  const std::string log = BOTLAB_SHARED_DIR "/botlab/logs/sweep_drive_square_10mx10m_5cm.log";
  const std::string truth = BOTLAB_SHARED_DIR "/botlab/maps/drive_square_10mx10m_5cm.map";
  if (!fs::exists(log) || !fs::exists(truth)) GTEST_SKIP() << "no ../shared/botlab";
  const std::string dir = ::testing::TempDir() + "/offline_real_drive_square";
  fs::remove_all(dir);
  const OfflineResult r = map_log(log, dir);
  EXPECT_EQ(r.stats.scans_processed, 125);
  const MapComparison c = compare_maps(r.map, load_map(truth));
  // The beam end points agree with the course map's walls, but that map (made by the course's SLAM,
  // from another run) has walls 2-3 cells thick and knows most cells outside the arena as weakly free
  // (-1) where this log's beams through the wall gaps hit, so the correlation is low by construction.
  // The 0.90 target is on the simulator logs.
  EXPECT_GE(c.correlation, 0.45);
  EXPECT_GE(c.coverage, 0.95);
  EXPECT_LE(c.disagreement_share, 0.15);

  // The outputs: every file, a summary that counts the scans, a slam.log with the input's timestamps.
  for (const char* f : {"map.map", "map.png", "map.pgm", "map.yaml", "slam.log", "summary.json"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  EXPECT_TRUE(load_map(dir + "/map.map") == r.map);
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scans"], 125);
  EXPECT_GT(j["real_time_factor"].get<double>(), 1.0);
  EXPECT_NEAR(j["log_duration_s"].get<double>(), 24.8, 0.2);
  LogReader out(dir + "/slam.log");
  int maps = 0, poses = 0;
  int64_t first = 0, last = 0;
  out.on<occupancy_grid_t>("SLAM_MAP", [&](const occupancy_grid_t& m, int64_t t) {
    ++maps;
    EXPECT_EQ(m.width, 200);
    if (!first) first = t;
    last = t;
  });
  out.on<pose_xyt_t>("SLAM_POSE", [&](const pose_xyt_t&, int64_t) { ++poses; });
  out.run();
  EXPECT_EQ(maps, 125);   // one per scan (the final map is the last one)
  EXPECT_EQ(poses, 125);  // the TRUE_POSE used, republished on SLAM_POSE with each scan's utime
  LogReader input(log);
  input.run();
  EXPECT_GE(first, input.stats().first_utime);
  EXPECT_LE(last, input.stats().last_utime);
}

// The stationary real log (13 Hz lidar, thetas running upward, some no-returns) maps cleanly.
TEST(SlamMappingOffline, RealStationaryLogMapsItsArena) {
  const std::string log = BOTLAB_SHARED_DIR "/botlab/logs/mapping_convex_10mx10m_5cm_offcenter.log";
  if (!fs::exists(log)) GTEST_SKIP() << "no ../shared/botlab";
  const OfflineResult r = map_log(log, "");
  EXPECT_EQ(r.stats.scans_processed, r.stats.scans_received);
  EXPECT_GT(r.stats.scans_processed, 250);
  EXPECT_NEAR(r.stats.last_scan_period_s, 0.072, 0.015);  // the measured 13 Hz period
  int occupied = 0, free_cells = 0;
  for (auto v : r.map.cells()) {
    occupied += v > 0;
    free_cells += v < 0;
  }
  EXPECT_GT(occupied, 200);
  EXPECT_GT(free_cells, 3000);
}
