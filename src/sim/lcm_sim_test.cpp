// The scripted mode end to end: logs are byte-identical for the same seed, a collision fails the
// route with its line, and the executable reports bad inputs clearly.
#include "sim/lcm_sim.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/mbot_encoder_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "sim/world_file.hpp"
#include "test_process.hpp"

using namespace botlab;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string tmp(const std::string& name) { return std::string(BOTLAB_BINARY_DIR) + "/sim_test_" + name; }

const char* kRoom = "loop -2 -2 2 -2 2 2 -2 2\nbox 1.2 1.2 0.3 0.3\n";
const char* kRoute = "wait 0.5\ngoto 0.8 0\nturn 90\ngoto 0.8 0.6\ndrive 0.1 -0.5 1\n";

ScriptedResult script(const std::string& route, uint32_t seed, const std::string& out) {
  SimParams p;
  p.seed = seed;
  ScriptedOptions o;
  o.out_path = out;
  return run_scripted(parse_world_file(kRoom, "room"), parse_route(route, "test.route"), p, o);
}

// Runs a command, returns its exit status and puts its stderr in *err.
int run(const std::string& cmd, std::string* err) {
  const botlab_test::CommandResult r = botlab_test::run_command(cmd + " 2>&1 >/dev/null", false);
  *err = r.output;
  return r.status;
}

}  // namespace

TEST(ScriptedMode, SameSeedGivesByteIdenticalLogs) {
  const ScriptedResult a = script(kRoute, 11, tmp("a.log"));
  const ScriptedResult b = script(kRoute, 11, tmp("b.log"));
  const ScriptedResult c = script(kRoute, 12, tmp("c.log"));
  ASSERT_TRUE(a.ok) << a.message;
  ASSERT_TRUE(c.ok) << c.message;
  const std::string la = slurp(tmp("a.log")), lb = slurp(tmp("b.log")), lc = slurp(tmp("c.log"));
  EXPECT_GT(la.size(), 100000u);
  EXPECT_TRUE(la == lb);
  EXPECT_FALSE(la == lc);
  EXPECT_EQ(a.collisions, 0);
  EXPECT_GT(a.scans, 20);
}

TEST(ScriptedMode, LogHoldsScansWithMatchingSlamPoses) {
  ASSERT_TRUE(script(kRoute, 3, tmp("d.log")).ok);
  LogReader r(tmp("d.log"));
  std::vector<int64_t> scan_times, pose_times;
  int64_t last_event = 0;
  bool ordered = true;
  r.on<lidar_t>("LIDAR", [&](const lidar_t& m, int64_t ts) {
    scan_times.push_back(m.utime);
    EXPECT_EQ(ts, m.utime);
    EXPECT_EQ(m.num_ranges, 300);
    EXPECT_EQ(m.utime, m.times.back());
  });
  r.on<pose_xyt_t>("SLAM_POSE", [&](const pose_xyt_t& m, int64_t) { pose_times.push_back(m.utime); });
  r.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t&, int64_t ts) {
    ordered = ordered && ts >= last_event;
    last_event = ts;
  });
  r.run();
  EXPECT_GT(scan_times.size(), 20u);
  EXPECT_EQ(scan_times, pose_times);
  EXPECT_TRUE(ordered);
  EXPECT_EQ(r.stats().wrong_type, 0);
}

TEST(ScriptedMode, RouteIntoAWallFailsNamingTheLine) {
  const ScriptedResult r = script("wait 0.2\ngoto 3 0\n", 1, tmp("e.log"));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.collisions, 1);
  EXPECT_NE(r.message.find("test.route:2: 'goto 3 0': the robot hit a wall at (1.85, 0.00)"), std::string::npos)
      << r.message;
}

TEST(ScriptedMode, ExecutableReportsBadInputs) {
  const std::string exe = botlab_test::bin_path("mbot_sim");
  if (!std::ifstream(exe)) GTEST_SKIP() << "mbot_sim not built";
  const std::string world = tmp("bad.world"), route = tmp("bad.route"), good_world = tmp("good.world");
  std::ofstream(world) << "wall 0 0 1 1\nbox 1 2\n";
  std::ofstream(good_world) << kRoom;
  std::ofstream(route) << "goto 0.5 0\nspin 3\n";
  std::string err;
  EXPECT_EQ(run(exe + " --world " + world + " --write-map " + tmp("x.map"), &err), 2);
  EXPECT_NE(err.find("bad.world:2: 'box' takes 4 to 5 numbers, got 2"), std::string::npos) << err;
  EXPECT_EQ(run(exe + " --world " + good_world + " --drive " + route + " --out " + tmp("x.log"), &err), 2);
  EXPECT_NE(err.find("bad.route:2: unknown command 'spin'"), std::string::npos) << err;
  std::ofstream(route) << "goto 5 0\n";
  EXPECT_EQ(run(exe + " --world " + good_world + " --drive " + route + " --out " + tmp("x.log"), &err), 3);
  EXPECT_NE(err.find("bad.route:1: 'goto 5 0': the robot hit a wall"), std::string::npos) << err;
  std::ofstream(route) << "wait 0.5\n";
  EXPECT_EQ(run(exe + " --world " + good_world + " --drive " + route + " --seed 4 --out " + tmp("y.log"), &err), 0) << err;
  EXPECT_EQ(run(exe + " --world " + good_world + " --drive " + route + " --seed 4 --out " + tmp("z.log"), &err), 0) << err;
  EXPECT_TRUE(slurp(tmp("y.log")) == slurp(tmp("z.log")));
}

TEST(ShippedLogs, ChannelsDurationsSizesAndDrift) {
  struct Expect {
    const char* name;
    double min_seconds;
    bool moves;
  };
  for (const Expect& e : {Expect{"convex_10mx10m_5cm", 20, false}, Expect{"drive_square_10mx10m_5cm", 60, true},
                          Expect{"obstacle_10mx10m_5cm", 60, true}}) {
    const std::string path = std::string(BOTLAB_DATA_DIR) + "/" + e.name + ".log";
    if (!std::ifstream(path)) GTEST_SKIP() << path << " not made yet (scripts/make_logs.sh)";
    EXPECT_LT(slurp(path).size(), 5u * 1024 * 1024) << e.name;
    LogReader r(path);
    std::map<std::string, int> n;
    TimedPose last_true, last_odom;
    r.on<lidar_t>("LIDAR", [&](const lidar_t&, int64_t) { ++n["LIDAR"]; });
    r.on<pose_xyt_t>("SLAM_POSE", [&](const pose_xyt_t&, int64_t) { ++n["SLAM_POSE"]; });
    r.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t& m, int64_t) {
      ++n["TRUE_POSE"];
      last_true = timed_pose_from_msg(m);
    });
    r.on<odometry_t>("ODOMETRY", [&](const odometry_t& m, int64_t) {
      ++n["ODOMETRY"];
      last_odom = timed_pose_from_msg(m);
    });
    r.on<mbot_encoder_t>("MBOT_ENCODERS", [&](const mbot_encoder_t&, int64_t) { ++n["MBOT_ENCODERS"]; });
    const LogReadStats& s = r.run();
    const double seconds = (s.last_utime - s.first_utime) * 1e-6;
    EXPECT_GE(seconds, e.min_seconds) << e.name;
    EXPECT_NEAR(n["LIDAR"], 5 * seconds, 2) << e.name;
    EXPECT_EQ(n["SLAM_POSE"], n["LIDAR"]) << e.name;
    EXPECT_NEAR(n["ODOMETRY"], 50 * seconds, 2) << e.name;
    EXPECT_NEAR(n["MBOT_ENCODERS"], 50 * seconds, 2) << e.name;
    EXPECT_NEAR(n["TRUE_POSE"], 100 * seconds, 2) << e.name;
    EXPECT_FALSE(s.truncated);
    // Driving, the odometry ends visibly off the truth (both frames start at 0,0,0).
    const double drift = distance(last_true.pose, last_odom.pose);
    if (e.moves) {
      EXPECT_GT(drift, 0.05) << e.name;
    } else {
      EXPECT_LT(drift, 1e-6) << e.name;
    }
  }
}
