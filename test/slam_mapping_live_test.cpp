// slam_main --mapping-only live on LCM, driven by /usr/bin/lcm-logplayer on this test's own port:
// SLAM_MAP must arrive, and the map the live run writes at SIGINT must match the offline map.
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
#include "slam/map_file.hpp"
#include "slam/map_metrics.hpp"
#include "slam/occupancy_grid_msg.hpp"
#include "slam/slam_offline.hpp"

using namespace botlab;
namespace fs = std::filesystem;

namespace {
constexpr const char* kUrl = "udpm://239.255.76.67:7811?ttl=0";

struct MapListener {
  std::atomic<int> count{0};
  occupancy_grid_t last;
};
}  // namespace

TEST(SlamMappingLive, LogplayerDrivesSlamMainAndTheMapMatchesOffline) {
  std::string log = BOTLAB_DATA_DIR "/obstacle_10mx10m_5cm.log";
  if (!fs::exists(log)) log = BOTLAB_SHARED_DIR "/botlab/logs/sweep_drive_square_10mx10m_5cm.log";
  if (!fs::exists(log)) GTEST_SKIP() << "neither data/obstacle_10mx10m_5cm.log nor ../shared/botlab";
  if (!fs::exists("/usr/bin/lcm-logplayer")) GTEST_SKIP() << "no /usr/bin/lcm-logplayer";

  SlamRunOptions opt;
  opt.pose_channel = "TRUE_POSE";
  opt.quiet = true;
  const OfflineResult offline = run_slam_offline(log, opt, SlamParams{});

  lcm::LCM lcm(kUrl);
  ASSERT_TRUE(lcm.good());
  MapListener listener;
  CheckedSubscriber sub(lcm);
  sub.subscribe<occupancy_grid_t>("SLAM_MAP", [&](const occupancy_grid_t& m, const std::string&) {
    listener.last = m;
    ++listener.count;
  });
  std::atomic<bool> stop{false};
  std::thread rx([&] {
    while (!stop) lcm.handleTimeout(50);
  });

  const std::string dir = ::testing::TempDir() + "/slam_live";
  fs::remove_all(dir);
  const std::string slam_out = ::testing::TempDir() + "/slam_live_stderr.txt";
  botlab_test::ChildProcess slam({botlab_test::bin_path("slam_main"), "--mapping-only", "--pose-channel", "TRUE_POSE",
                                  "--lcm-url", kUrl, "--out", dir, "--no-progress"},
                                 {}, slam_out);
  ASSERT_TRUE(slam.started());
  ASSERT_TRUE(botlab_test::wait_for_output(slam, slam_out, "Ctrl-C to stop")) << "slam_main never subscribed";
  botlab_test::ChildProcess player({"/usr/bin/lcm-logplayer", "--speed=16", "--regexp=^(LIDAR|TRUE_POSE)$",
                              std::string("--lcm-url=") + kUrl, log}, {});
  ASSERT_TRUE(player.started());
  EXPECT_EQ(player.wait_for(std::chrono::seconds(60)), 0) << "lcm-logplayer";
  // The last maps in flight: wait for the map of every scan the offline run processed (bounded: a datagram
  // lost on a loaded machine is allowed for below).
  const auto map_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (listener.count.load() < offline.stats.scans_processed && std::chrono::steady_clock::now() < map_deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  slam.signal(SIGINT);
  EXPECT_EQ(slam.wait_for(std::chrono::seconds(20)), 0) << "slam_main after SIGINT";
  stop = true;
  rx.join();

  EXPECT_GT(listener.count.load(), 10);
  OccupancyGrid last;
  std::string error;
  ASSERT_TRUE(grid_from_msg(listener.last, &last, &error)) << error;
  EXPECT_EQ(last.width(), offline.map.width());
  ASSERT_TRUE(fs::exists(dir + "/map.map"));
  const OccupancyGrid live = load_map(dir + "/map.map");
  ASSERT_EQ(live.num_cells(), offline.map.num_cells());
  std::size_t same = 0;
  for (std::size_t i = 0; i < live.num_cells(); ++i) same += live.at_index(i) == offline.map.at_index(i);
  // The same messages in the same order give the same map; a datagram lost on a loaded machine may not.
  EXPECT_GE(static_cast<double>(same) / live.num_cells(), 0.99);
  EXPECT_GE(map_correlation(live, offline.map), 0.98);
  std::printf("live map: %zu of %zu cells equal to the offline map; %d SLAM_MAP messages received\n", same,
              live.num_cells(), listener.count.load());
}
