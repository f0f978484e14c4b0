// Live test of the motion_planner process over LCM (ports 7730-7731, ttl=0): publish a map, a pose and
// a goal, check that a safe CONTROLLER_PATH arrives.
#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>

#include "planning/obstacle_distance_grid.hpp"
#include "planning/path_msg.hpp"
#include "planning/path_safety.hpp"
#include "planning/planning_test_grids.hpp"
#include "slam/occupancy_grid_msg.hpp"
#include "test_process.hpp"

namespace botlab {
namespace {

using namespace test;

std::string url_for(int port) { return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0"; }

struct PathSink {
  std::vector<robot_path_t> paths;
};
void on_path(const lcm::ReceiveBuffer*, const std::string&, const robot_path_t* m, PathSink* sink) {
  sink->paths.push_back(*m);
}

// A 4 m x 2 m room with a wall across it and one door.
OccupancyGrid room() {
  OccupancyGrid g = free_grid(80, 40);
  for (int y = 0; y < 40; ++y)
    if (y < 26 || y > 34) g(40, y) = kOccCell;
  return g;
}

// Publishes the map, the pose and (when send_goal) the goal every 100 ms until a path arrives.
std::vector<robot_path_t> drive(int port, bool send_goal, const std::vector<std::string>& extra_args) {
  const std::string exe = botlab_test::bin_path("motion_planner");
  std::vector<std::string> args{exe, "--lcm-url", url_for(port), "--once", "--timeout", "20", "-q"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  lcm::LCM lcm(url_for(port));
  EXPECT_TRUE(lcm.good());
  PathSink sink;
  // subscribeFunction: GCC's UBSan flags LCM's member-pointer dispatch of subscribe() (a false positive).
  lcm.subscribeFunction("CONTROLLER_PATH", &on_path, &sink);
  const std::string log = ::testing::TempDir() + "/motion_planner_live_" + std::to_string(port) + ".log";
  botlab_test::ChildProcess planner(args, {}, log);
  EXPECT_TRUE(planner.started());
  const occupancy_grid_t map = grid_to_msg(room(), 1000);
  pose_xyt_t pose{1000, 0.5f, 0.5f, 0.0f};
  pose_xyt_t goal{1000, 3.5f, 0.5f, 0.0f};
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (sink.paths.empty() && std::chrono::steady_clock::now() < end) {
    lcm.publish("SLAM_MAP", &map);
    lcm.publish("SLAM_POSE", &pose);
    if (send_goal) lcm.publish("MOTION_PLANNER_GOAL", &goal);
    lcm.handleTimeout(100);
  }
  // It exits after --once; if it does not, the ChildProcess ends it by its pid.
  EXPECT_EQ(planner.wait_for(std::chrono::seconds(5)), 0) << "motion_planner --once; see " << log;
  return sink.paths;
}

void expect_safe_path(const std::vector<robot_path_t>& paths) {
  ASSERT_FALSE(paths.empty()) << "no CONTROLLER_PATH arrived";
  const std::vector<Pose2D> path = path_from_msg(paths.front());
  ASSERT_GE(path.size(), 3u);  // start, the door, goal
  EXPECT_NEAR(path.front().x, 0.5, 1e-6);
  EXPECT_NEAR(path.back().x, 3.5, 1e-6);
  EXPECT_NEAR(path.back().y, 0.5, 1e-6);
  ObstacleDistanceGrid d;
  d.update(room());
  const PathSafety s = check_path_safety(path, d, 0.1);
  EXPECT_TRUE(s.safe) << s.problem;
}

TEST(MotionPlannerLive, GoalFromTheGoalChannelGetsASafePath) { expect_safe_path(drive(7730, true, {})); }

TEST(MotionPlannerLive, GoalFromTheCommandLineGetsASafePath) {
  expect_safe_path(drive(7731, false, {"--goal", "3.5", "0.5"}));
}

}  // namespace
}  // namespace botlab
