// Live test of the motion_controller process over LCM (port 7760, ttl=0): a path and fresh poses make it
// drive at the command rate; poses that stop coming make it stop; SIGTERM ends it with a stop command.
#include <signal.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/mbot_motor_command_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>

#include "common/time_utils.hpp"
#include "test_process.hpp"

namespace botlab {
namespace {

const std::string kUrl = "udpm://239.255.76.67:7760?ttl=0";

struct Sink {
  std::vector<std::pair<double, mbot_motor_command_t>> cmds;  // (arrival s, command)
  void on(const lcm::ReceiveBuffer*, const std::string&, const mbot_motor_command_t* m) {
    cmds.push_back({monotonic_seconds(), *m});
  }
};

pose_xyt_t pose_msg(int64_t utime, double x) {
  pose_xyt_t p;
  p.utime = utime;
  p.x = static_cast<float>(x);
  p.y = 0;
  p.theta = 0;
  return p;
}

// Handles LCM for `seconds`, calling `each` every 50 ms.
template <class F>
void pump(lcm::LCM& lcm, double seconds, F&& each) {
  const double end = monotonic_seconds() + seconds;
  double next = 0;
  while (monotonic_seconds() < end) {
    if (monotonic_seconds() >= next) {
      each();
      next = monotonic_seconds() + 0.05;
    }
    lcm.handleTimeout(10);
  }
}

TEST(MotionControllerLive, DrivesOnAPathStopsOnStalePosesAndOnSigterm) {
  const std::string exe = botlab_test::bin_path("motion_controller");
  lcm::LCM lcm(kUrl);
  ASSERT_TRUE(lcm.good());
  Sink sink;
  // subscribeFunction: GCC's UBSan flags LCM's member-pointer dispatch of subscribe() (a false positive).
  lcm.subscribeFunction(
      "MBOT_MOTOR_COMMAND",
      +[](const lcm::ReceiveBuffer* b, const std::string& c, const mbot_motor_command_t* m, Sink* s) { s->on(b, c, m); },
      &sink);
  const std::string log = ::testing::TempDir() + "/motion_controller_live.log";
  const std::string config = ::testing::TempDir() + "/motion_controller_live.yaml";
  {
    std::ofstream f(config);
    f << "pose_timeout_s: 0.3\n";
  }
  botlab_test::ChildProcess controller({exe, "--lcm-url", kUrl, "--rate-hz", "40", "--config", config,
                                        "--pose-channel", "TRUE_POSE", "--duration", "20"},
                                       {}, log);
  ASSERT_TRUE(controller.started());
  ASSERT_TRUE(botlab_test::wait_for_output(controller, log, "commands on")) << "motion_controller never subscribed";

  robot_path_t path;
  path.utime = utime_now();
  path.path_length = 2;
  path.path = {pose_msg(0, 0.0), pose_msg(0, 3.0)};
  // The robot's own clock is 1000 s ahead of this machine's: --clock sync copes.
  const int64_t offset = 1'000'000'000;
  pump(lcm, 1.5, [&] {
    lcm.publish("CONTROLLER_PATH", &path);
    const pose_xyt_t p = pose_msg(utime_now() + offset, 0.0);
    lcm.publish("TRUE_POSE", &p);
  });
  const std::size_t driving_end = sink.cmds.size();
  // Poses stop: within the timeout (+ braking) the commands go to zero.
  pump(lcm, 1.0, [] {});
  const std::size_t stale_end = sink.cmds.size();
  controller.signal(SIGTERM);
  pump(lcm, 0.3, [] {});
  EXPECT_EQ(controller.wait_for(std::chrono::seconds(5)), 0) << "motion_controller after SIGTERM; see " << log;

  ASSERT_GT(driving_end, 20u);
  // The command rate: ~40 Hz while driving (30..50 allows for scheduling).
  const double span = sink.cmds[driving_end - 1].first - sink.cmds[0].first;
  const double rate = (driving_end - 1) / span;
  EXPECT_GT(rate, 30.0);
  EXPECT_LT(rate, 50.0);
  double max_v = 0;
  for (std::size_t i = 0; i < driving_end; ++i) max_v = std::max(max_v, double(sink.cmds[i].second.trans_v));
  EXPECT_GT(max_v, 0.2);  // it drove
  ASSERT_GT(stale_end, driving_end + 10);
  EXPECT_EQ(sink.cmds[stale_end - 1].second.trans_v, 0.0f);  // stopped on stale poses
  EXPECT_EQ(sink.cmds.back().second.trans_v, 0.0f);
  EXPECT_EQ(sink.cmds.back().second.angular_v, 0.0f);
}

}  // namespace
}  // namespace botlab
