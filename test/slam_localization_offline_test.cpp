// Monte Carlo localization through slam_main's orchestration (--localization-only) on the shipped
// simulator logs and their maps, the offline outputs, and a log without odometry.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/lcm_log.hpp"
#include "common/tum.hpp"
#include "slam/map_file.hpp"
#include "slam/slam_offline.hpp"
#include "test_process.hpp"

using namespace botlab;
namespace fs = std::filesystem;

namespace {
std::string data(const std::string& name) { return std::string(BOTLAB_DATA_DIR) + "/" + name; }

SlamParams localization_params(const std::string& map) {
  SlamParams p;
  p.mode = SlamMode::kLocalizationOnly;
  p.localization_map = load_map(map);
  p.pf.seed = 7;
  return p;
}

OfflineResult run(const std::string& log, const std::string& out_dir, const SlamParams& p) {
  SlamRunOptions opt;
  opt.out_dir = out_dir;
  opt.quiet = true;
  return run_slam_offline(log, opt, p);
}
}  // namespace

// Localization targets: mean position error <= 3 cm, max <= 10 cm, mean heading error <= 1.5 degrees.
TEST(SlamLocalizationOffline, ShippedLogsLocalizeWithinTheTargets) {
  int found = 0;
  for (const char* name : {"obstacle_10mx10m_5cm", "drive_square_10mx10m_5cm"}) {
    const std::string log = data(std::string(name) + ".log"), map = data(std::string(name) + ".map");
    if (!fs::exists(log) || !fs::exists(map)) continue;
    ++found;
    const OfflineResult r = run(log, "", localization_params(map));
    ASSERT_TRUE(r.summary["error"].is_object()) << name;
    const auto& e = r.summary["error"];
    EXPECT_GT(e["poses"].get<int>(), 300) << name;
    EXPECT_LE(e["mean_m"].get<double>(), 0.03) << name;
    EXPECT_LE(e["max_m"].get<double>(), 0.10) << name;
    EXPECT_LE(e["mean_heading_deg"].get<double>(), 1.5) << name;
    EXPECT_EQ(r.summary["filter"]["scans_lost"].get<int>(), 0) << name;
    std::printf("%s: mean %.2f cm, RMSE %.2f cm, max %.2f cm, heading %.2f deg\n", name,
                100 * e["mean_m"].get<double>(), 100 * e["rmse_m"].get<double>(), 100 * e["max_m"].get<double>(),
                e["mean_heading_deg"].get<double>());
  }
  if (found == 0) GTEST_SKIP() << "no shipped logs in data/";
}

// The outputs of a run: trajectory.tum (one pose per scan), truth.tum, SLAM_POSE and SLAM_PARTICLES in
// slam.log, the error in summary.json; the same seed gives the same trajectory.
TEST(SlamLocalizationOffline, OutputsAndDeterminism) {
  const std::string log = data("drive_square_10mx10m_5cm.log"), map = data("drive_square_10mx10m_5cm.map");
  if (!fs::exists(log) || !fs::exists(map)) GTEST_SKIP() << "no shipped logs in data/";
  const std::string dir = ::testing::TempDir() + "/slam_localization_outputs";
  fs::remove_all(dir);
  SlamParams p = localization_params(map);
  p.pf.num_particles = 300;
  p.pf.kld.enabled = false;  // a fixed count, checked below
  const OfflineResult r = run(log, dir, p);
  for (const char* f : {"map.map", "map.png", "slam.log", "summary.json", "trajectory.tum", "truth.tum"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  const auto traj = read_tum(dir + "/trajectory.tum");
  EXPECT_EQ(static_cast<int64_t>(traj.size()), r.stats.scans_processed);
  EXPECT_GT(read_tum(dir + "/truth.tum").size(), traj.size());
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["mode"], "localization-only");
  EXPECT_EQ(j["particle_filter"]["num_particles"], 300);
  EXPECT_LE(j["error"]["mean_m"].get<double>(), 0.03);

  LogReader out(dir + "/slam.log");
  int poses = 0, particle_msgs = 0, maps = 0;
  out.on<pose_xyt_t>("SLAM_POSE", [&](const pose_xyt_t&, int64_t) { ++poses; });
  out.on<particles_t>("SLAM_PARTICLES", [&](const particles_t& m, int64_t) {
    ++particle_msgs;
    EXPECT_EQ(m.num_particles, 300);
    double sum = 0;
    for (const auto& q : m.particles) sum += q.weight;
    EXPECT_NEAR(sum, 1.0, 1e-6);
  });
  out.on<occupancy_grid_t>("SLAM_MAP", [&](const occupancy_grid_t&, int64_t) { ++maps; });
  out.run();
  EXPECT_EQ(poses, r.stats.scans_processed);
  EXPECT_EQ(particle_msgs, r.stats.scans_processed);
  EXPECT_EQ(maps, 1);  // the fixed map, once

  const OfflineResult again = run(log, "", p);
  EXPECT_EQ(again.summary["error"]["rmse_m"], r.summary["error"]["rmse_m"]);
}

// A log whose ODOMETRY was removed: a clear error naming the channel, and slam_main exits non-zero.
TEST(SlamLocalizationOffline, LogWithoutOdometryIsAClearError) {
  const std::string log = data("obstacle_10mx10m_5cm.log"), map = data("obstacle_10mx10m_5cm.map");
  if (!fs::exists(log) || !fs::exists(map)) GTEST_SKIP() << "no shipped logs in data/";
  const std::string stripped = ::testing::TempDir() + "/slam_no_odometry.log";
  {
    LogReader in(log);
    LogWriter out(stripped);
    int n = 0;
    in.on_any([&](const std::string& ch, const void* d, int len, int64_t t) {
      if (ch != "ODOMETRY" && n++ < 3000) out.write_raw(ch, t, d, len);
    });
    in.run();
  }
  try {
    run(stripped, "", localization_params(map));
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ODOMETRY"), std::string::npos) << e.what();
  }
  SlamParams slam;
  slam.mode = SlamMode::kFullSlam;
  EXPECT_THROW(run(stripped, "", slam), std::runtime_error);

  for (const std::string& mode : {"--localization-only " + map, std::string()}) {
    const botlab_test::CommandResult c = botlab_test::run_command(botlab_test::bin_path("slam_main") + " " + mode + " --log " + stripped +
                                        " --out " + ::testing::TempDir() + "/slam_no_odometry_out --no-progress");
    EXPECT_NE(c.status, 0) << c.output;
    EXPECT_NE(c.status, -1) << c.output;  // exited, not killed by a signal
    EXPECT_NE(c.output.find("no ODOMETRY message"), std::string::npos) << c.output;
  }
}
