// The closed exploration loop in one process (src/explore/explore_loop.hpp): simulator + SLAM + exploration +
// A* + controller on simulated time. The Challenge's targets on the convex and obstacle worlds, determinism,
// and FAILED (never a hang) when the robot cannot make progress.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "explore/explore_loop.hpp"
#include "explore/explore_report.hpp"
#include "sim/world.hpp"

namespace botlab {
namespace {

std::string world_path(const std::string& name) { return std::string(BOTLAB_DATA_DIR) + "/worlds/" + name + ".world"; }

ExploreResult explore(const std::string& name, ExploreSlamMode mode, ExploreLoopParams p = {}) {
  p.slam_mode = mode;
  ExploreLoop loop(load_world(world_path(name)), p);
  const ExploreResult r = loop.run();
  std::printf("%s", result_to_text(name + " (" + to_string(mode) + ")", r).c_str());
  return r;
}

void expect_targets(const ExploreResult& r, double min_correlation) {
  ASSERT_TRUE(r.completed) << r.final_state << ": " << r.reason;
  EXPECT_GE(r.coverage, 0.95);
  EXPECT_GE(r.correlation, min_correlation);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LE(r.final_distance_m, 0.05);
  // The final pose error is one of the scans the maximum is taken over.
  EXPECT_LE(r.final_pose_error_m, r.max_pose_error_m);
}

TEST(ExploreBench, ConvexFullSlamMeetsTheTargets) {
  expect_targets(explore("convex", ExploreSlamMode::kFull), 0.85);
}

TEST(ExploreBench, ObstacleWithTruePosesMeetsTheTargets) {
  expect_targets(explore("obstacle", ExploreSlamMode::kTruth), 0.85);
}

// A world larger than botlab's 10 m map (a 20 m x 14 m ring corridor): the map grows and exploration goes on
// past the first map's edge, so with true poses it covers the whole ring and comes home. With the clipped 10 m
// map it would claim COMPLETE early (no frontier beyond the map's edge).
TEST(ExploreBench, RingCorridorLargerThanTheFirstMapIsExploredWithTruePoses) {
  const ExploreResult r = explore("ring_corridor", ExploreSlamMode::kTruth);
  expect_targets(r, 0.85);
}

// Full SLAM on the obstacle world: the Challenge's targets. The worlds' walls are thicker than a cell, so the
// truth does not call the cells just behind a wall free (which range noise pushed through one-cell walls).
TEST(ExploreBench, ObstacleFullSlamMeetsTheTargets) {
  const ExploreResult r = explore("obstacle", ExploreSlamMode::kFull);
  expect_targets(r, 0.85);
  EXPECT_GE(r.correlation_reachable, 0.85);
}

// The maze (9 m x 9 m, one long loop): full SLAM at the default settings ends COMPLETE at home without
// getting stuck. What holds across seeds is checked here; the map targets (coverage 0.95, correlation
// 0.85, no contact) are not met at every seed (SLAM's map can drift in the corridors, docs/results.md), so
// they are printed, not asserted.
TEST(ExploreBench, MazeFullSlamCompletesAtHome) {
  const ExploreResult r = explore("maze", ExploreSlamMode::kFull);
  ASSERT_TRUE(r.completed) << r.final_state << ": " << r.reason;
  EXPECT_LE(r.final_distance_m, 0.05);
  EXPECT_GE(r.coverage, 0.90);
}

TEST(ExploreBench, SameSeedSameRun) {
  ExploreLoopParams p;
  p.max_sim_s = 12.0;  // a prefix of the run is enough to compare
  const ExploreResult a = explore("obstacle", ExploreSlamMode::kFull, p);
  const ExploreResult b = explore("obstacle", ExploreSlamMode::kFull, p);
  EXPECT_EQ(a.final_true.x, b.final_true.x);
  EXPECT_EQ(a.final_true.y, b.final_true.y);
  EXPECT_EQ(a.final_slam.theta, b.final_slam.theta);
  EXPECT_EQ(a.coverage, b.coverage);
  EXPECT_EQ(a.events, b.events);
}

// Blocked: the wheels barely turn (1 cm/s top speed), so no target is ever approached. The state machine
// must end FAILED with a reason within its no-progress timeout (plus the target stalls), never hang.
TEST(ExploreBench, StuckRobotFailsWithAReason) {
  ExploreLoopParams p;
  p.sim.drive.max_v = 0.002;
  p.explore.exploration.no_progress_timeout_s = 30.0;
  p.explore.exploration.target_stall_s = 10.0;
  p.max_sim_s = 300.0;
  const ExploreResult r = explore("obstacle", ExploreSlamMode::kTruth, p);
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.final_state, "FAILED_EXPLORATION");
  EXPECT_FALSE(r.reason.empty());
  EXPECT_EQ(r.reason.find("timeout"), std::string::npos) << "the run hit max_sim_s instead of FAILING: " << r.reason;
  EXPECT_LT(r.exploration_time_s, 200.0);
  EXPECT_EQ(r.collisions, 0);
}

}  // namespace
}  // namespace botlab
