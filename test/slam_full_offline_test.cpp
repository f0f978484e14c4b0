// Full SLAM through slam_main's orchestration (no mode flag) on the shipped simulator logs, fixed seed.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "common/lcm_log.hpp"
#include "slam/map_file.hpp"
#include "slam/map_metrics.hpp"
#include "slam/slam_offline.hpp"
#include "test_process.hpp"

using namespace botlab;
namespace fs = std::filesystem;

namespace {
std::string data(const std::string& name) { return std::string(BOTLAB_DATA_DIR) + "/" + name; }

// slam_main's full-SLAM defaults at the tests' fixed seed.
SlamParams full_slam_params(bool loop_closure) {
  SlamParams p;
  p.mode = SlamMode::kFullSlam;
  p.pf.seed = 3;
  p.pf.num_particles = 300;  // slam_main's full SLAM default
  p.slam_loop_closure = loop_closure;
  return p;
}
}  // namespace

// Full-SLAM targets: trajectory RMSE <= 5 cm, max <= 12 cm, final map correlation >= 0.85.
TEST(SlamFullOffline, ShippedLogsWithinTheTargets) {
  int found = 0;
  for (const char* name : {"obstacle_10mx10m_5cm", "drive_square_10mx10m_5cm"}) {
    const std::string log = data(std::string(name) + ".log"), map = data(std::string(name) + ".map");
    if (!fs::exists(log) || !fs::exists(map)) continue;
    ++found;
    const SlamParams p = full_slam_params(false);
    SlamRunOptions opt;
    opt.quiet = true;
    const std::string dir = ::testing::TempDir() + "/slam_full_" + name;
    fs::remove_all(dir);
    opt.out_dir = std::string(name) == "obstacle_10mx10m_5cm" ? dir : "";
    const OfflineResult r = run_slam_offline(log, opt, p);
    ASSERT_TRUE(r.summary["error"].is_object()) << name;
    const auto& e = r.summary["error"];
    EXPECT_LE(e["rmse_m"].get<double>(), 0.05) << name;
    EXPECT_LE(e["max_m"].get<double>(), 0.12) << name;
    const MapComparison c = compare_maps(r.map, load_map(map));
    const double correlation = c.correlation;
    EXPECT_GE(c.correlation, 0.85) << name;
    EXPECT_GT(r.summary["scans_mapped"].get<int>(), 100) << name;
    std::printf("%s: RMSE %.2f cm, max %.2f cm, heading %.2f deg, correlation %.4f, coverage %.4f\n", name,
                100 * e["rmse_m"].get<double>(), 100 * e["max_m"].get<double>(), e["mean_heading_deg"].get<double>(),
                c.correlation, c.coverage);
    if (opt.out_dir.empty()) continue;
    // SLAM_POSE per scan, SLAM_MAP as it grows, SLAM_PARTICLES.
    LogReader out(dir + "/slam.log");
    int poses = 0, maps = 0, particles = 0;
    out.on<pose_xyt_t>("SLAM_POSE", [&](const pose_xyt_t&, int64_t) { ++poses; });
    out.on<occupancy_grid_t>("SLAM_MAP", [&](const occupancy_grid_t&, int64_t) { ++maps; });
    out.on<particles_t>("SLAM_PARTICLES", [&](const particles_t&, int64_t) { ++particles; });
    out.run();
    EXPECT_EQ(poses, r.stats.scans_processed);
    EXPECT_EQ(particles, r.stats.scans_processed);
    EXPECT_EQ(maps, r.stats.maps_published);
    EXPECT_GE(maps, r.stats.scans_mapped);  // after every scan that changed the map
    EXPECT_TRUE(fs::exists(dir + "/trajectory.tum"));
    EXPECT_TRUE(fs::exists(dir + "/truth.tum"));
    // slam_eval on the directory: the same ATE as summary.json, odometry much worse, the map measures.
    const botlab_test::CommandResult ev = botlab_test::run_command(
        botlab_test::bin_path("slam_eval") + " " + dir + " --log " + log + " --truth-map " + map + " --json", false);
    ASSERT_EQ(ev.status, 0) << ev.output;
    const nlohmann::json j = nlohmann::json::parse(ev.output);
    EXPECT_NEAR(j["trajectory"]["rmse_m"].get<double>(), e["rmse_m"].get<double>(), 1e-5);
    EXPECT_GT(j["odometry"]["rmse_m"].get<double>(), 3 * j["trajectory"]["rmse_m"].get<double>());
    EXPECT_NEAR(j["map"]["correlation"].get<double>(), correlation, 1e-3);
    for (const char* f : {"truth.tum", "trajectory.tum", "odometry.tum"})
      EXPECT_TRUE(fs::exists(dir + "/eval/" + f)) << f;
  }
  if (found == 0) GTEST_SKIP() << "no shipped logs in data/";
}

// Full SLAM with loop closure (SlamParams::slam_loop_closure, off by default): the shipped logs stay
// within the same targets, loops are closed (on the obstacle log), the map is rebuilt at the optimised poses
// and DIR/trajectory_optimized.tum holds a pose per scan, also within the targets.
TEST(SlamFullOffline, LoopClosureKeepsTheShippedLogsWithinTheTargets) {
  int found = 0, closures = 0, optimizations = 0;
  for (const char* name : {"obstacle_10mx10m_5cm", "drive_square_10mx10m_5cm"}) {
    const std::string log = data(std::string(name) + ".log"), map = data(std::string(name) + ".map");
    if (!fs::exists(log) || !fs::exists(map)) continue;
    ++found;
    const SlamParams p = full_slam_params(true);
    SlamRunOptions opt;
    opt.quiet = true;
    const std::string dir = ::testing::TempDir() + "/slam_full_loop_" + name;
    fs::remove_all(dir);
    opt.out_dir = dir;
    const OfflineResult r = run_slam_offline(log, opt, p);
    ASSERT_TRUE(r.summary["error"].is_object()) << name;
    ASSERT_TRUE(r.summary["error_optimized"].is_object()) << name;
    const auto& e = r.summary["error"];
    const auto& o = r.summary["error_optimized"];
    EXPECT_LE(e["rmse_m"].get<double>(), 0.05) << name;
    EXPECT_LE(e["max_m"].get<double>(), 0.12) << name;
    EXPECT_LE(o["rmse_m"].get<double>(), 0.05) << name;
    EXPECT_LE(o["max_m"].get<double>(), 0.12) << name;
    EXPECT_EQ(o["poses"].get<int>(), e["poses"].get<int>()) << name;
    closures += r.summary["loop_closure"]["loop_closures"].get<int>();
    optimizations += r.summary["loop_closure"]["optimizations"].get<int>();
    const MapComparison c = compare_maps(r.map, load_map(map));
    EXPECT_GE(c.correlation, 0.85) << name;
    EXPECT_TRUE(fs::exists(dir + "/trajectory_optimized.tum")) << name;
    std::printf("%s with loop closure: RMSE %.2f cm (optimised %.2f cm), max %.2f cm (%.2f cm), correlation %.4f, "
                "%d closures\n",
                name, 100 * e["rmse_m"].get<double>(), 100 * o["rmse_m"].get<double>(), 100 * e["max_m"].get<double>(),
                100 * o["max_m"].get<double>(), c.correlation, r.summary["loop_closure"]["loop_closures"].get<int>());
  }
  if (found == 0) GTEST_SKIP() << "no shipped logs in data/";
  // The loops were closed somewhere (the obstacle log's circuit; the drive-square log may not need one).
  EXPECT_GT(closures, 0);
  EXPECT_GT(optimizations, 0);
}
