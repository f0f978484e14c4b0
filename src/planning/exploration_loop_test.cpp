// The exploration loop on the real parts, without SLAM or the simulator: the exploration state machine
// plans with A* (MotionPlanner::plan_between, as motion_planner does), the motion controller drives a
// kinematic unicycle along the paths, and a perfect ray-casting mapper stands in for SLAM. It checks that
// the parts fit: frontier goals are goals A* accepts, the controller follows pruned A* paths without
// touching walls, and the run ends COMPLETE at home.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "mbot/motion_controller.hpp"
#include "planning/exploration.hpp"
#include "planning/exploration_defaults.hpp"
#include "planning/exploration_test_util.hpp"
#include "planning/motion_planner.hpp"
#include "slam/map_file.hpp"

namespace botlab {
namespace {

using test::TruthWorld;

using test::make_world;

// Distance from (x, y) to the nearest wall cell's square (0 inside one), within `window` cells.
double clearance(const TruthWorld& w, double x, double y, int window = 6) {
  const GridGeometry& g = w.truth.geometry();
  const CellIndex c = g.world_to_cell(x, y);
  double best = 1e9;
  for (int dy = -window; dy <= window; ++dy)
    for (int dx = -window; dx <= window; ++dx) {
      const int cx = c.x + dx, cy = c.y + dy;
      if (!w.wall(cx, cy)) continue;
      const double x0 = g.origin_x + cx * g.meters_per_cell, y0 = g.origin_y + cy * g.meters_per_cell;
      const double ddx = std::max({x0 - x, 0.0, x - (x0 + g.meters_per_cell)});
      const double ddy = std::max({y0 - y, 0.0, y - (y0 + g.meters_per_cell)});
      best = std::min(best, std::hypot(ddx, ddy));
    }
  return best;
}

struct LoopResult {
  ExplorationStatus status;
  Pose2D final_pose;
  double sim_s = 0.0;
  double min_clearance = 1e9;
  double driven_m = 0.0;
  double coverage = 0.0;
};

// Share of the truth's free cells reachable from the start (4-connected) that the map knows as free.
double coverage(const TruthWorld& w, const OccupancyGrid& map) {
  const GridGeometry& g = w.truth.geometry();
  std::vector<uint8_t> seen(g.num_cells(), 0);
  std::vector<CellIndex> q{g.world_to_cell(0, 0)};
  seen[g.index(q[0])] = 1;
  int known = 0;
  for (std::size_t h = 0; h < q.size(); ++h) {
    const CellIndex c = q[h];
    known += map(c.x, c.y) < 0;
    const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (auto& k : d) {
      const CellIndex n{c.x + k[0], c.y + k[1]};
      if (g.contains(n) && !w.wall(n.x, n.y) && !seen[g.index(n)]) {
        seen[g.index(n)] = 1;
        q.push_back(n);
      }
    }
  }
  return static_cast<double>(known) / static_cast<double>(q.size());
}

LoopResult run_loop(const TruthWorld& world, double max_s) {
  // The closed loop's own settings (motion_planner --explore, explore_bench): robot radius 0.12 m (> the
  // 0.1 m disc + half a cell) and pruned segments kept further from walls than that.
  const ExploreSettings settings = default_explore_settings();
  MotionPlanner planner(settings.planner);
  ExplorationParams ep = settings.exploration;
  ep.frontiers.safety_margin_m = 0.05;
  Exploration ex(ep, [&planner](const Pose2D& s, const Pose2D& g, const OccupancyGrid&) {
    const PlannedPath p = planner.plan_between(s, g);
    return PathQueryResult{p.result.found(), p.poses, p.result.message};
  });
  MotionController controller;
  OccupancyGrid map(world.truth.geometry());
  Pose2D pose;
  LoopResult r;
  double v = 0, w = 0;
  const int64_t t0 = 1'000'000'000;
  const bool verbose = std::getenv("BOTLAB_VERBOSE") != nullptr;
  ex.update(t0, nullptr, nullptr);
  for (int64_t ms = 0; ms <= static_cast<int64_t>(max_s * 1000); ++ms) {
    const int64_t t = t0 + ms * 1000;
    if (ms % 200 == 0) {  // a scan is mapped: 5 Hz, the exploration updates on it
      world.reveal(pose, &map);
      planner.on_map(map);
      const ExplorationStep s = ex.update(t, &pose, &map);
      if (verbose)
        for (const auto& e : s.events) std::printf("%7.2f s  %s\n", ms * 1e-3, e.c_str());
      if (s.publish_path) controller.set_path(s.path);
      if (ex.finished()) break;
    }
    if (ms % 100 == 0) controller.set_pose({t, pose});  // poses at 10 Hz
    if (ms % 40 == 0) {                                 // commands at 25 Hz
      const ControllerOutput o = controller.step(t);
      v = o.v;
      w = o.w;
    }
    const Pose2D next = unicycle_step(pose, v, w, 1e-3);
    r.driven_m += distance(pose, next);
    pose = next;
    if (ms % 10 == 0) r.min_clearance = std::min(r.min_clearance, clearance(world, pose.x, pose.y));
    r.sim_s = ms * 1e-3;
  }
  r.status = ex.status();
  r.final_pose = pose;
  r.coverage = coverage(world, map);
  return r;
}

TEST(ExplorationLoop, RoomWithInnerWallCompletesWithoutTouchingWalls) {
  const TruthWorld world = make_world(4.0, 3.0, -0.75, -1.5, [](double x, double y) {
    const bool inside = x > -0.4 && x < 2.5 && y > -0.9 && y < 0.9;
    const bool inner = x > 1.0 && x < 1.1 && y < 0.3;
    return !inside || inner;
  });
  const LoopResult r = run_loop(world, 300.0);
  ASSERT_EQ(r.status.state, ExplorationState::kCompleted) << r.status.reason;
  EXPECT_LE(distance(r.final_pose, Pose2D{}), 0.05);
  EXPECT_GE(r.min_clearance, 0.10);  // the robot's 0.1 m disc never overlapped a wall cell
  std::printf("room with inner wall: COMPLETE after %.1f s, %.2f m driven, min clearance %.3f m, %.3f m from home\n",
              r.sim_s, r.driven_m, r.min_clearance, distance(r.final_pose, Pose2D{}));
}

TEST(ExplorationLoop, EShapedWorldCompletes) {
  // An E: a spine on the left and three arms to the right, separated by two walls from the right.
  const TruthWorld world = make_world(5.0, 5.0, -1.0, -2.5, [](double x, double y) {
    const bool inside = x > -0.5 && x < 3.0 && y > -2.0 && y < 2.0;
    const bool slot1 = x > 0.6 && y > -0.9 && y < -0.6;  // walls between the arms, open on the left
    const bool slot2 = x > 0.6 && y > 0.6 && y < 0.9;
    return !inside || slot1 || slot2;
  });
  const LoopResult r = run_loop(world, 400.0);
  ASSERT_EQ(r.status.state, ExplorationState::kCompleted) << r.status.reason;
  EXPECT_LE(distance(r.final_pose, Pose2D{}), 0.05);
  EXPECT_GE(r.min_clearance, 0.10);
  std::printf("E world: COMPLETE after %.1f s, %.2f m driven, min clearance %.3f m, %.3f m from home\n", r.sim_s,
              r.driven_m, r.min_clearance, distance(r.final_pose, Pose2D{}));
}

// The project's simulator worlds (data/worlds/*.map: walls +127), with a perfect 4 m lidar standing in for
// SLAM: exploration logic, A* and the controller alone. (explore_bench runs them with the simulator + SLAM.)
class WorldLoop : public ::testing::TestWithParam<const char*> {};

void explore_world(const char* name) {
  TruthWorld world;
  world.truth = load_map(std::string(BOTLAB_DATA_DIR) + "/worlds/" + name + ".map");
  world.max_range_m = 4.0;
  world.beams = 360;
  const LoopResult r = run_loop(world, 900.0);
  ASSERT_EQ(r.status.state, ExplorationState::kCompleted) << r.status.reason;
  EXPECT_LE(distance(r.final_pose, Pose2D{}), 0.05);
  EXPECT_GE(r.min_clearance, 0.10);
  EXPECT_GE(r.coverage, 0.95);
  std::printf("%s: COMPLETE after %.1f s, %.2f m driven, coverage %.3f, min clearance %.3f m, %.3f m from home\n",
              name, r.sim_s, r.driven_m, r.coverage, r.min_clearance, distance(r.final_pose, Pose2D{}));
}

TEST_P(WorldLoop, CompletesAtHomeWithFullCoverageAndNoContact) { explore_world(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Worlds, WorldLoop, ::testing::Values("convex", "obstacle", "o_loop", "figure8", "e_shape"));

// The maze takes ~270 simulated s (several wall-clock seconds, more under sanitizers): its own CTest entry
// (exploration_loop_maze) runs it; the DISABLED_ prefix keeps it out of the main entry.
TEST(ExplorationLoopMaze, DISABLED_MazeCompletes) { explore_world("maze"); }

}  // namespace
}  // namespace botlab
