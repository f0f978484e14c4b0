// Hostile live messages through the consumers of SLAM's outputs (LCM, ttl=0, ports 7830-7839):
//  - motion_controller: a pose stamped in the far future must not be driven on (before, it stayed "newest"
//    forever and every real pose after it was ignored); odometry stamped in the far future must not make
//    every real pose stale (the clock estimate took it as the present); a restarted pose clock (a
//    restarted simulator) is followed, not frozen on the last pose of the old clock;
//  - motion_planner: a pose stamped in the far future is not planned from, nor taken by --explore as the
//    present of its message clock;
//  - botgui's live feed (LcmFeed into a StateModel): a pose from the far future does not stay the latest
//    pose, and later scans are still placed with the real poses; misaligned scans (num_ranges smaller
//    than the arrays) are not shown.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/exploration_status_t.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/mbot_motor_command_t.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>
#include <lcmtypes/timestamp_t.hpp>

#include "botgui/lcm_feed.hpp"
#include "botgui/state_model.hpp"
#include "common/lcm_subscribe.hpp"
#include "common/time_utils.hpp"
#include "planning/path_msg.hpp"
#include "slam/occupancy_grid.hpp"
#include "slam/occupancy_grid_msg.hpp"
#include "test_process.hpp"

using namespace botlab;
using namespace botlab_test;

namespace {

std::string url(int port) { return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0"; }

// RELIABILITY_LIVE_BIN_DIR runs another build's executables (to show a test failing on older code).
std::string exe(const std::string& name) {
  const char* dir = std::getenv("RELIABILITY_LIVE_BIN_DIR");
  return dir != nullptr ? std::string(dir) + "/" + name : bin_path(name);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

pose_xyt_t pose_msg(int64_t utime, double x, double y = 0.0) {
  pose_xyt_t p{};
  p.utime = utime;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  return p;
}

// ---- motion_controller -------------------------------------------------------------------------------

struct Commands {
  std::mutex mu;
  std::vector<std::pair<std::chrono::steady_clock::time_point, mbot_motor_command_t>> cmds;
  // Mean forward speed commanded within [from, to).
  double mean_v(std::chrono::steady_clock::time_point from, std::chrono::steady_clock::time_point to, int* n) {
    std::lock_guard<std::mutex> lock(mu);
    double sum = 0.0;
    *n = 0;
    for (const auto& c : cmds)
      if (c.first >= from && c.first < to) sum += c.second.trans_v, ++*n;
    return *n > 0 ? sum / *n : 0.0;
  }
};

// The test plays the robot: a clock, poses at 10 Hz, odometry at 50 Hz and timesync at 2 Hz, a straight
// path from x = 0 to x = kGoalX, and a robot that moves along x as the last motor command says.
class ControllerRig {
 public:
  explicit ControllerRig(int port)
      : lcm_(url(port)), log_(::testing::TempDir() + "/reliability_live_controller_" + std::to_string(port) + ".log") {
    EXPECT_TRUE(lcm_.good());
    sub_ = std::make_unique<CheckedSubscriber>(lcm_);
    sub_->subscribe<mbot_motor_command_t>("MBOT_MOTOR_COMMAND", [this](const mbot_motor_command_t& m, const std::string&) {
      std::lock_guard<std::mutex> lock(cmds_.mu);
      cmds_.cmds.push_back({std::chrono::steady_clock::now(), m});
    });
    child_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{exe("motion_controller"), "--lcm-url", url(port), "--verbose"}, std::vector<std::string>{},
        log_);
    EXPECT_TRUE(child_->started());
    EXPECT_TRUE(wait([&] { return read_file(log_).find("commands on") != std::string::npos; }, 10.0)) << read_file(log_);
  }
  ~ControllerRig() { child_->stop(); }

  // Runs the robot for `seconds` (or until it stands at the goal, when `until_reached`), every stamp
  // moved by `stamp_shift`. Returns whether it stands at the goal.
  bool run(double seconds, int64_t stamp_shift = 0, bool until_reached = false) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<int64_t>(seconds * 1e6));
    double last = monotonic_seconds();
    while (std::chrono::steady_clock::now() < end) {
      const double now_s = monotonic_seconds();
      x_ += last_v() * (now_s - last);
      last = now_s;
      if (until_reached && reached()) return true;
      const int64_t t = now() + stamp_shift;
      if (tick_ % 5 == 0) {
        const pose_xyt_t p = pose_msg(t, x_);
        lcm_.publish("SLAM_POSE", &p);
      }
      odometry_t o{};
      o.utime = t;
      o.x = static_cast<float>(x_);
      lcm_.publish("ODOMETRY", &o);
      if (tick_ % 25 == 0) {
        timestamp_t ts{};
        ts.utime = t;
        lcm_.publish("MBOT_TIMESYNC", &ts);
        if (!path_sent_ || tick_ % 100 == 0) send_path();
      }
      ++tick_;
      lcm_.handleTimeout(20);
    }
    return reached();
  }
  // At the goal and no longer commanded to move.
  bool reached() {
    int n = 0;
    const auto to = std::chrono::steady_clock::now();
    const double v = cmds_.mean_v(to - std::chrono::milliseconds(400), to, &n);
    return std::fabs(x_ - kGoalX) < 0.25 && n > 3 && std::fabs(v) < 0.01;
  }
  double x() const { return x_; }
  void send_path() {
    const robot_path_t path = path_to_msg({{0.0, 0.0, 0.0}, {0.5 * kGoalX, 0.0, 0.0}, {kGoalX, 0.0, 0.0}}, now());
    lcm_.publish("CONTROLLER_PATH", &path);
    path_sent_ = true;
  }
  template <class Msg>
  void publish(const std::string& ch, const Msg& m) {
    lcm_.publish(ch, &m);
  }
  // Mean trans_v over the commands received in the last `seconds` of the previous run().
  double recent_v(double seconds) {
    const auto to = std::chrono::steady_clock::now();
    const auto from = to - std::chrono::microseconds(static_cast<int64_t>(seconds * 1e6));
    int n = 0;
    const double v = cmds_.mean_v(from, to, &n);
    EXPECT_GT(n, 5) << "no motor commands";
    return v;
  }
  std::string log() const { return read_file(log_); }
  static constexpr double kGoalX = 2.0;

 private:
  static int64_t now() { return 1'700'000'000'000'000 + seconds_to_utime(monotonic_seconds()); }
  static bool wait(const std::function<bool()>& pred, double s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<int64_t>(s * 1e6));
    while (!pred() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return pred();
  }
  lcm::LCM lcm_;
  std::string log_;
  Commands cmds_;
  std::unique_ptr<CheckedSubscriber> sub_;
  std::unique_ptr<ChildProcess> child_;
  int tick_ = 0;
  bool path_sent_ = false;
  double x_ = 0.0;
  double last_v() {
    std::lock_guard<std::mutex> lock(cmds_.mu);
    return cmds_.cmds.empty() ? 0.0 : cmds_.cmds.back().second.trans_v;
  }
};

constexpr double kDriving = 0.05;  // m/s: a controller on its path commands more than this

TEST(ReliabilityLiveController, APoseFromTheFarFutureIsNotDrivenOn) {
  ControllerRig rig(7830);
  rig.run(1.5);
  ASSERT_GT(rig.recent_v(0.5), kDriving) << "the controller should drive the path\n" << rig.log();
  // One pose stamped 2^62 us (and one 2^60), at the end of the path: taken, it would be the newest pose for
  // ever, every real pose after it ignored as older, and the controller would stop where the robot is not.
  rig.publish("SLAM_POSE", pose_msg(int64_t{1} << 62, ControllerRig::kGoalX));
  rig.publish("SLAM_POSE", pose_msg(int64_t{1} << 60, ControllerRig::kGoalX));
  const double before = rig.x();
  EXPECT_TRUE(rig.run(20.0, 0, true)) << "the robot did not reach the goal: stopped at x = " << rig.x()
                                      << " (it was at " << before << ")\n" << rig.log();
}

// ClockSync resets on the next real message after a single stamp from the future, so this one guards the
// filter rather than a failure seen before it.
TEST(ReliabilityLiveController, OdometryFromTheFarFutureDoesNotMakeRealPosesStale) {
  ControllerRig rig(7831);
  rig.run(1.5);
  ASSERT_GT(rig.recent_v(0.5), kDriving) << rig.log();
  odometry_t o{};
  o.utime = int64_t{1} << 60;
  rig.publish("ODOMETRY", o);
  timestamp_t ts{};
  ts.utime = int64_t{1} << 60;
  rig.publish("MBOT_TIMESYNC", ts);
  EXPECT_TRUE(rig.run(20.0, 0, true)) << "stopped at x = " << rig.x() << "\n" << rig.log();
}

TEST(ReliabilityLiveController, ARestartedPoseClockIsFollowed) {
  ControllerRig rig(7832);
  rig.run(1.5);
  ASSERT_GT(rig.recent_v(0.5), kDriving) << rig.log();
  // The simulator restarts mid-path: its clock starts again an hour earlier. A controller frozen on the old
  // clock's last pose never sees the robot move on and does not stop at the goal.
  EXPECT_TRUE(rig.run(20.0, -3'600'000'000, true)) << "the restarted clock was not followed: x = " << rig.x()
                                                    << "\n" << rig.log();
}

// ---- motion_planner ----------------------------------------------------------------------------------

// A 4 m x 2 m free room with walls around, its lower-left corner at (x0, y0).
OccupancyGrid room(double x0 = 0.0, double y0 = 0.0) {
  OccupancyGrid g(GridGeometry{x0, y0, 0.05, 80, 40});
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 80; ++x) g(x, y) = (x == 0 || y == 0 || x == 79 || y == 39) ? 100 : -100;
  return g;
}

TEST(ReliabilityLivePlanner, APoseFromTheFarFutureIsNotPlannedFrom) {
  lcm::LCM lcm(url(7833));
  ASSERT_TRUE(lcm.good());
  std::mutex mu;
  std::vector<robot_path_t> paths;
  CheckedSubscriber sub(lcm);
  sub.subscribe<robot_path_t>("CONTROLLER_PATH", [&](const robot_path_t& m, const std::string&) {
    std::lock_guard<std::mutex> lock(mu);
    paths.push_back(m);
  });
  const std::string log = ::testing::TempDir() + "/reliability_live_planner.log";
  ChildProcess planner({exe("motion_planner"), "--lcm-url", url(7833), "--timeout", "30"}, {}, log);
  ASSERT_TRUE(planner.started());
  const occupancy_grid_t map = grid_to_msg(room(), 1'700'000'000'000'000);
  auto stamp = [] { return 1'700'000'000'000'000 + seconds_to_utime(monotonic_seconds()); };
  auto count = [&] {
    std::lock_guard<std::mutex> lock(mu);
    return paths.size();
  };
  // The map and the real pose (0.5, 0.5) until the planner is up (it plans nothing without a goal); a
  // loaded machine (the sanitizer build) may take seconds to start it, so this waits on its line, not a count.
  // The line is printed once it listens; what was sent before it may be lost, so three more rounds follow it.
  const auto up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  int rounds_after_up = 0;
  while (std::chrono::steady_clock::now() < up && rounds_after_up < 3) {
    lcm.publish("SLAM_MAP", &map);
    const pose_xyt_t p = pose_msg(stamp(), 0.5, 0.5);
    lcm.publish("SLAM_POSE", &p);
    lcm.handleTimeout(100);
    if (read_file(log).find("Ctrl-C to stop") != std::string::npos) ++rounds_after_up;
  }
  ASSERT_NE(read_file(log).find("Ctrl-C to stop"), std::string::npos) << "the planner did not start\n" << read_file(log);
  // A pose stamped 2^62 us at (3, 1.5), then at once a goal: the path must start at the real pose.
  const pose_xyt_t fake = pose_msg(int64_t{1} << 62, 3.0, 1.5);
  lcm.publish("SLAM_POSE", &fake);
  const pose_xyt_t goal = pose_msg(stamp(), 3.5, 0.5);
  lcm.publish("MOTION_PLANNER_GOAL", &goal);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (count() == 0 && std::chrono::steady_clock::now() < end) lcm.handleTimeout(50);
  planner.stop();
  ASSERT_GT(count(), 0u) << "no path\n" << read_file(log);
  const std::vector<Pose2D> path = path_from_msg(paths.front());
  ASSERT_FALSE(path.empty());
  std::printf("planner: first path starts at (%.2f, %.2f)\n", path.front().x, path.front().y);
  EXPECT_NEAR(path.front().x, 0.5, 0.1) << "planned from the pose stamped in the far future";
  EXPECT_NEAR(path.front().y, 0.5, 0.1);
}

// ---- botgui's live feed --------------------------------------------------------------------------------

lidar_t scan_msg(int64_t utime, int n = 90) {
  lidar_t m{};
  m.utime = utime;
  m.num_ranges = n;
  for (int i = 0; i < n; ++i) {
    m.ranges.push_back(1.0f);
    m.thetas.push_back(static_cast<float>(2 * M_PI * i / n));
    m.times.push_back(utime + 200'000 * i / (n - 1));
    m.intensities.push_back(0.0f);
  }
  return m;
}

TEST(ReliabilityLiveBotgui, APoseFromTheFarFutureDoesNotFreezeTheView) {
  lcm::LCM lcm(url(7834));
  ASSERT_TRUE(lcm.good());
  gui::StateModel model;
  gui::LcmFeed feed(lcm, ChannelNames{}, &model);  // the viewer's live feed, in this process
  int64_t t = 1'700'000'000'000'000;
  auto pump = [&] {
    while (lcm.handleTimeout(30) > 0) {
    }
  };
  // Real poses at 10 Hz and a scan, then one pose stamped 2^62 at (9, 9), then real poses again.
  for (int i = 0; i < 20; ++i, t += 100'000) {
    const pose_xyt_t p = pose_msg(t, 0.01 * i);
    lcm.publish("SLAM_POSE", &p);
    pump();
  }
  const pose_xyt_t fake = pose_msg(int64_t{1} << 62, 9.0, 9.0);
  lcm.publish("SLAM_POSE", &fake);
  pump();
  const int64_t scan_t = t;
  for (int i = 0; i < 10; ++i, t += 100'000) {
    const pose_xyt_t p = pose_msg(t, 0.5 + 0.01 * i);
    lcm.publish("SLAM_POSE", &p);
    pump();
  }
  const lidar_t scan = scan_msg(scan_t);
  lcm.publish("LIDAR", &scan);
  pump();
  const gui::GuiState& s = model.state();
  const auto latest = s.poses[static_cast<int>(gui::PoseSource::kSlam)].latest;
  ASSERT_TRUE(latest.has_value());
  EXPECT_LT(latest->pose.x, 1.0) << "the pose from the far future is shown as the latest";
  EXPECT_LT(latest->utime, int64_t{1} << 61);
  std::vector<WorldRay> rays;
  gui::PoseSource used = gui::PoseSource::kTrue;
  EXPECT_TRUE(gui::place_latest_scan(s, false, &rays, &used)) << "the scan after it cannot be placed";
  EXPECT_EQ(used, gui::PoseSource::kSlam);
  // Placed with the real poses of its time (x 0.50-0.52), not interpolated toward the pose from the future.
  ASSERT_FALSE(rays.empty());
  EXPECT_NEAR(rays.front().x0, 0.51, 0.05) << "the scan was placed with the wrong poses";

  // A scan whose num_ranges (10) is smaller than its arrays (90 beams sent): not shown.
  std::vector<uint8_t> bytes(scan.getEncodedSize());
  lidar_t later = scan_msg(t);
  later.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  const int32_t smaller = 10;
  for (int i = 0; i < 4; ++i) bytes[16 + i] = static_cast<uint8_t>(static_cast<uint32_t>(smaller) >> (24 - 8 * i));
  lcm.publish("LIDAR", bytes.data(), static_cast<unsigned>(bytes.size()));
  pump();
  ASSERT_TRUE(model.state().scan.has_value());
  EXPECT_EQ(model.state().scan->size(), 90u) << "a misaligned scan was shown";
  EXPECT_EQ(model.state().scan->utime, scan_t);
}

}  // namespace

// motion_planner --explore runs its state machine on the message clock (the newest SLAM stamp): a pose from
// the far future taken as that clock's present would freeze it there (every status stamped with it, every
// timer stopped).
namespace {
TEST(ReliabilityLiveExplore, APoseFromTheFarFutureDoesNotStopTheMessageClock) {
  lcm::LCM lcm(url(7835));
  ASSERT_TRUE(lcm.good());
  std::mutex mu;
  std::vector<int64_t> status_utimes;
  CheckedSubscriber sub(lcm);
  sub.subscribe<exploration_status_t>("EXPLORATION_STATUS", [&](const exploration_status_t& m, const std::string&) {
    std::lock_guard<std::mutex> lock(mu);
    status_utimes.push_back(m.utime);
  });
  const std::string log = ::testing::TempDir() + "/reliability_live_explore.log";
  ChildProcess planner({exe("motion_planner"), "--lcm-url", url(7835), "--explore", "--timeout", "30"}, {}, log);
  ASSERT_TRUE(planner.started());
  const auto up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (read_file(log).find("Ctrl-C to stop") == std::string::npos && std::chrono::steady_clock::now() < up)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const int64_t t0 = 1'700'000'000'000'000;
  int64_t t = t0;
  auto send = [&](int n) {
    for (int i = 0; i < n; ++i, t += 100'000) {
      if (i % 5 == 0) {
        const occupancy_grid_t map = grid_to_msg(room(-2.0, -1.0), t);  // home (0, 0) in the middle
        lcm.publish("SLAM_MAP", &map);
      }
      const pose_xyt_t p = pose_msg(t, 0.0, 0.0);
      lcm.publish("SLAM_POSE", &p);
      const auto next = std::chrono::steady_clock::now() + std::chrono::milliseconds(30);
      while (std::chrono::steady_clock::now() < next) lcm.handleTimeout(10);
    }
  };
  send(20);
  const pose_xyt_t fake = pose_msg(int64_t{1} << 62, 0.0, 0.0);
  lcm.publish("SLAM_POSE", &fake);
  std::size_t after = 0;
  {
    std::lock_guard<std::mutex> lock(mu);
    after = status_utimes.size();
  }
  send(20);
  for (int i = 0; i < 20; ++i) lcm.handleTimeout(10);
  planner.stop();
  std::lock_guard<std::mutex> lock(mu);
  ASSERT_GT(status_utimes.size(), after + 5) << read_file(log);
  const int64_t last = status_utimes.back();
  std::printf("explore: last status stamped %lld (the last pose %lld)\n", static_cast<long long>(last),
              static_cast<long long>(t - 100'000));
  EXPECT_LT(last, int64_t{1} << 61) << "the message clock was taken to the far future";
  EXPECT_GT(last, t0 + 2'000'000) << "the message clock stopped";
  EXPECT_EQ(read_file(log).find("no progress"), std::string::npos) << "its timers jumped:\n" << read_file(log);
}
}  // namespace
