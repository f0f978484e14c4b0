// slam_main --localization-only and full SLAM live on LCM, driven by /usr/bin/lcm-logplayer on this
// test's own port (7810): SLAM_POSE and SLAM_PARTICLES must arrive, and the summary the live run
// writes at SIGINT must report errors against TRUE_POSE within the shipped-log targets. The test waits on
// events only: slam_main's "subscribed" line before playing, the pose of the last scan played before SIGINT.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "test_process.hpp"

#include "common/lcm_subscribe.hpp"
#include <fstream>

#include <nlohmann/json.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/particles_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

using namespace botlab;
namespace fs = std::filesystem;

namespace {
constexpr const char* kUrl = "udpm://239.255.76.67:7810?ttl=0";

void run_live(const std::vector<std::string>& mode_args, const std::string& name, double max_mean_m) {
  const std::string log = BOTLAB_DATA_DIR "/drive_square_10mx10m_5cm.log";
  const std::string map = BOTLAB_DATA_DIR "/drive_square_10mx10m_5cm.map";
  if (!fs::exists(log) || !fs::exists(map)) GTEST_SKIP() << "no data/drive_square_10mx10m_5cm.log";
  if (!fs::exists("/usr/bin/lcm-logplayer")) GTEST_SKIP() << "no /usr/bin/lcm-logplayer";
  lcm::LCM lcm(kUrl);
  ASSERT_TRUE(lcm.good());
  std::atomic<int> poses{0}, particles{0};
  std::atomic<int64_t> last_scan_utime{-1}, last_pose_utime{-1};
  CheckedSubscriber sub(lcm);
  // SLAM_POSE carries its scan's utime (docs/design.md 3): the pose of the last scan is the end of the run.
  sub.subscribe<pose_xyt_t>("SLAM_POSE", [&](const pose_xyt_t& m, const std::string&) {
    ++poses;
    last_pose_utime = m.utime;
  });
  sub.subscribe<lidar_t>("LIDAR", [&](const lidar_t& m, const std::string&) { last_scan_utime = m.utime; });
  sub.subscribe<particles_t>("SLAM_PARTICLES", [&](const particles_t&, const std::string&) { ++particles; });
  std::atomic<bool> stop{false};
  std::thread rx([&] {
    while (!stop) lcm.handleTimeout(50);
  });
  const std::string dir = ::testing::TempDir() + "/slam_live_" + name;
  fs::remove_all(dir);
  const std::string slam_out = dir + "_stderr.txt";
  std::vector<std::string> args = {botlab_test::bin_path("slam_main"), "--lcm-url", kUrl, "--out", dir,
                                   "--no-progress"};
  args.insert(args.end(), mode_args.begin(), mode_args.end());
  botlab_test::ChildProcess slam(args, {}, slam_out);
  ASSERT_TRUE(slam.started());
  ASSERT_TRUE(botlab_test::wait_for_output(slam, slam_out, "Ctrl-C to stop")) << "slam_main never subscribed";
  botlab_test::ChildProcess player({"/usr/bin/lcm-logplayer", "--speed=8", "--regexp=^(LIDAR|ODOMETRY|TRUE_POSE)$",
                              std::string("--lcm-url=") + kUrl, log}, {});
  ASSERT_TRUE(player.started());
  EXPECT_EQ(player.wait_for(std::chrono::seconds(60)), 0) << "lcm-logplayer";
  // Live slam_main processes the newest scan, so the last one played is always processed (bounded: its
  // datagram may be lost on a loaded machine).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (last_pose_utime.load() < last_scan_utime.load() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  slam.signal(SIGINT);
  EXPECT_EQ(slam.wait_for(std::chrono::seconds(20)), 0) << "slam_main after SIGINT; see " << slam_out;
  stop = true;
  rx.join();
  EXPECT_GT(poses.load(), 250);  // 353 scans; a datagram may be lost on a loaded machine
  EXPECT_GT(particles.load(), 250);
  ASSERT_TRUE(fs::exists(dir + "/summary.json"));
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j["error"].is_object()) << j.dump(2);
  EXPECT_LE(j["error"]["mean_m"].get<double>(), max_mean_m);
  EXPECT_TRUE(fs::exists(dir + "/trajectory.tum"));
  EXPECT_TRUE(fs::exists(dir + "/truth.tum"));
  std::printf("%s live: %d SLAM_POSE, %d SLAM_PARTICLES received; mean error %.2f cm\n", name.c_str(),
              poses.load(), particles.load(), 100 * j["error"]["mean_m"].get<double>());
}
}  // namespace

TEST(SlamLocalizationLive, LocalizationOnAPlayedLogPublishesPosesAndParticlesWithinTheErrorTarget) {
  run_live({"--localization-only", BOTLAB_DATA_DIR "/drive_square_10mx10m_5cm.map", "--num-particles", "300"},
           "localization", 0.03);
}

TEST(SlamLocalizationLive, FullSlamOnAPlayedLogPublishesPosesAndParticlesWithinTheErrorTarget) {
  run_live({}, "slam", 0.05);
}
