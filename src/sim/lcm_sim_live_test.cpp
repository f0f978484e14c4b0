// Live mode on LCM (own port 7700, ttl=0): mbot_sim publishes every sensor channel on simulated time
// and follows MBOT_MOTOR_COMMAND.
#include <chrono>
#include <fstream>
#include <map>
#include <thread>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/mbot_encoder_t.hpp>
#include <lcmtypes/mbot_motor_command_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/timestamp_t.hpp>

#include "common/lcm_subscribe.hpp"
#include "test_process.hpp"
#include <lcmtypes/pose_xyt_t.hpp>


namespace {

constexpr const char* kUrl = "udpm://239.255.76.67:7700?ttl=0";

struct Recorder {
  std::map<std::string, int> counts;
  double last_x = 0;
  int64_t first_utime = 0;
  int64_t last_lidar_utime = 0, last_lidar_end = 0;
};

}  // namespace

TEST(LiveMode, PublishesSensorsAndFollowsCommands) {
  const std::string exe = botlab_test::bin_path("mbot_sim");
  const std::string world = std::string(BOTLAB_BINARY_DIR) + "/sim_live_test.world";
  if (!std::ifstream(exe)) GTEST_SKIP() << "mbot_sim not built";
  std::ofstream(world) << "loop -2 -2 2 -2 2 2 -2 2\n";
  lcm::LCM lcm(kUrl);
  ASSERT_TRUE(lcm.good());
  Recorder rec;
  botlab::CheckedSubscriber sub(lcm);
  auto count = [&](const auto&, const std::string& ch) { ++rec.counts[ch]; };
  sub.subscribe<odometry_t>("ODOMETRY", count);
  sub.subscribe<mbot_encoder_t>("MBOT_ENCODERS", count);
  sub.subscribe<timestamp_t>("MBOT_TIMESYNC", count);
  sub.subscribe<pose_xyt_t>("SLAM_POSE", count);
  sub.subscribe<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t& m, const std::string& ch) {
    ++rec.counts[ch];
    rec.last_x = m.x;
    if (!rec.first_utime) rec.first_utime = m.utime;
  });
  sub.subscribe<lidar_t>("LIDAR", [&](const lidar_t& m, const std::string& ch) {
    ++rec.counts[ch];
    rec.last_lidar_utime = m.utime;
    rec.last_lidar_end = m.times.back();
  });

  std::vector<std::string> args = {exe, "--world", world, "--speed", "4", "--duration", "6", "--seed", "3",
                                   "--lcm-url", kUrl, "--quiet"};
  botlab_test::ChildProcess sim(args);
  ASSERT_TRUE(sim.started());

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  int status = -1;
  while (elapsed() < 10.0) {
    mbot_motor_command_t cmd;
    cmd.utime = 0;
    cmd.trans_v = 0.3f;
    cmd.angular_v = 0.0f;
    lcm.publish("MBOT_MOTOR_COMMAND", &cmd);
    lcm.handleTimeout(20);
    status = sim.wait_for(std::chrono::milliseconds(0));
    if (status >= 0) break;
  }
  const bool exited = status >= 0;
  if (!exited) sim.stop();
  while (lcm.handleTimeout(50) > 0) {
  }
  EXPECT_TRUE(exited) << "mbot_sim did not stop after --duration";
  EXPECT_EQ(status, 0);
  // 6 simulated seconds: ~30 scans, ~300 odometry, ~600 true poses (UDP on loopback: allow a few losses).
  EXPECT_GE(rec.counts["LIDAR"], 25);
  EXPECT_GE(rec.counts["ODOMETRY"], 250);
  EXPECT_GE(rec.counts["MBOT_ENCODERS"], 250);
  EXPECT_GE(rec.counts["TRUE_POSE"], 500);
  EXPECT_GE(rec.counts["MBOT_TIMESYNC"], 10);
  EXPECT_EQ(rec.counts["SLAM_POSE"], 0);  // live: SLAM's job
  EXPECT_EQ(rec.first_utime, 1'700'000'000'000'000);  // simulated time, not the wall clock
  EXPECT_EQ(rec.last_lidar_utime, rec.last_lidar_end);
  // It drove forward at 0.3 m/s until the wall at x = 2 stopped it (1.85 m at most).
  EXPECT_GT(rec.last_x, 1.0);
  EXPECT_LE(rec.last_x, 1.851);
}
