#include "planning/exploration.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <functional>

#include "planning/exploration_test_util.hpp"

namespace botlab {
namespace {

using test::TruthWorld;

constexpr int64_t kT0 = 1'000'000'000;
int64_t at(double s) { return kT0 + static_cast<int64_t>(s * 1e6); }

using test::make_world;

// A 3 m x 1.8 m room around the start, with an inner wall from the bottom that leaves a 0.6 m opening at
// the top: the right half is hidden behind it at the start.
TruthWorld room_with_inner_wall() {
  return make_world(4.0, 3.0, -0.75, -1.5, [](double x, double y) {
    const bool outside = x < -0.45 || x > 2.55 || y < -0.95 || y > 0.95;
    const bool border = !outside && (x < -0.4 || x > 2.5 || y < -0.9 || y > 0.9);
    const bool inner = x > 1.0 && x < 1.1 && y < 0.3;
    return outside || border || inner;
  });
}

PathPlanner grid_planner() {
  return [](const Pose2D& s, const Pose2D& g, const OccupancyGrid& m) { return test::grid_planner(s, g, m); };
}

struct LoopRun {
  std::vector<ExplorationState> states;   // distinct consecutive states
  std::vector<std::string> events;
  Pose2D final_pose;
  double end_s = 0.0;
  ExplorationStatus final_status;
  OccupancyGrid map;
  int paths = 0;
};

// Closed loop with a perfect mapper and a perfect path follower at speed_mps, updates every 0.1 s.
LoopRun explore(const TruthWorld& world, Exploration& ex, double max_s = 400.0, double speed_mps = 0.4,
            const std::function<void(const Pose2D&, OccupancyGrid*)>& mapper = nullptr, Pose2D start = {}) {
  LoopRun r;
  OccupancyGrid map(world.truth.geometry());
  Pose2D pose = start;
  test::Follower follower;
  r.states.push_back(ex.state());
  ex.update(at(0), nullptr, nullptr);  // nothing yet
  for (double t = 0.1; t <= max_s; t += 0.1) {
    pose = follower.step(pose, speed_mps * 0.1);
    if (mapper) mapper(pose, &map);
    else world.reveal(pose, &map);
    const ExplorationStep s = ex.update(at(t), &pose, &map);
    for (const auto& e : s.events) {
      r.events.push_back(e);
      if (std::getenv("BOTLAB_VERBOSE")) std::printf("%6.1f s  %s\n", t, e.c_str());
    }
    if (s.publish_path) {
      follower.set_path(s.path);
      ++r.paths;
    }
    if (s.status.state != r.states.back()) r.states.push_back(s.status.state);
    if (s.status.state == ExplorationState::kExploringMap) {
      EXPECT_EQ(s.status.status, ExplorationStatusCode::kInProgress);
    }
    r.end_s = t;
    if (ex.finished()) break;
  }
  r.final_pose = pose;
  r.final_status = ex.status();
  r.map = map;
  return r;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += e + "\n";
  return s;
}

// Share of the truth's free cells reachable from the start (4-connected flood) that the map knows free.
double coverage(const TruthWorld& w, const OccupancyGrid& map) {
  const GridGeometry& g = w.truth.geometry();
  std::vector<uint8_t> seen(g.num_cells(), 0);
  std::vector<CellIndex> q{g.world_to_cell(0, 0)};
  seen[g.index(q[0])] = 1;
  int total = 0, known = 0;
  for (std::size_t h = 0; h < q.size(); ++h) {
    const CellIndex c = q[h];
    ++total;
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
  return static_cast<double>(known) / total;
}

TEST(Exploration, ExploresReturnsHomeAndCompletes) {
  const TruthWorld world = room_with_inner_wall();
  Exploration ex(ExplorationParams{}, grid_planner());
  const LoopRun r = explore(world, ex);
  ASSERT_EQ(r.final_status.state, ExplorationState::kCompleted) << joined(r.events) << r.final_status.reason;
  EXPECT_EQ(r.final_status.status, ExplorationStatusCode::kComplete);
  // INITIALIZING -> EXPLORING_MAP -> ... -> RETURNING_HOME -> COMPLETED
  ASSERT_GE(r.states.size(), 4u);
  EXPECT_EQ(r.states[0], ExplorationState::kInitializing);
  EXPECT_EQ(r.states[1], ExplorationState::kExploringMap);
  EXPECT_EQ(r.states[r.states.size() - 2], ExplorationState::kReturningHome);
  EXPECT_EQ(r.states.back(), ExplorationState::kCompleted);
  EXPECT_LE(distance(r.final_pose, Pose2D{}), ExplorationParams{}.home_tolerance_m);
  EXPECT_GE(coverage(world, r.map), 0.95) << joined(r.events);
  EXPECT_TRUE(ex.set_aside().empty()) << joined(r.events);
}

TEST(Exploration, InitializingUntilAMapWithKnownCellsAndAPose) {
  Exploration ex(ExplorationParams{}, grid_planner());
  const TruthWorld world = room_with_inner_wall();
  OccupancyGrid empty(world.truth.geometry());
  const Pose2D pose;
  ExplorationStep s = ex.update(at(0), &pose, nullptr);
  EXPECT_EQ(s.status.state, ExplorationState::kInitializing);
  EXPECT_FALSE(s.publish_path);  // the robot does not move before the first scan is mapped
  s = ex.update(at(0.1), &pose, &empty);
  EXPECT_EQ(s.status.state, ExplorationState::kInitializing);  // a map without a scan in it
  EXPECT_FALSE(s.publish_path);
  OccupancyGrid map = empty;
  world.reveal(pose, &map);
  s = ex.update(at(0.2), nullptr, &map);
  EXPECT_EQ(s.status.state, ExplorationState::kExploringMap);
  EXPECT_TRUE(s.publish_path);
  EXPECT_TRUE(s.status.has_target);
  ASSERT_FALSE(s.path.empty());
}

TEST(Exploration, FailsWhenNoMapArrives) {
  ExplorationParams p;
  p.init_timeout_s = 5.0;
  Exploration ex(p, grid_planner());
  const Pose2D pose;
  ExplorationStep s;
  for (double t = 0; t < 6.0; t += 0.5) s = ex.update(at(t), &pose, nullptr);
  EXPECT_EQ(s.status.state, ExplorationState::kFailed);
  EXPECT_EQ(s.status.status, ExplorationStatusCode::kFailed);
  EXPECT_NE(s.status.reason.find("no map"), std::string::npos) << s.status.reason;
}

TEST(Exploration, FailsWhenTheRobotMakesNoProgress) {
  // The robot is blocked (it never moves): targets are set aside one by one, then FAILED, never a hang.
  ExplorationParams p;
  p.target_stall_s = 4.0;
  p.no_progress_timeout_s = 15.0;
  const TruthWorld world = room_with_inner_wall();
  Exploration ex(p, grid_planner());
  const LoopRun r = explore(world, ex, 60.0, 0.0, nullptr, Pose2D{0.8, 0.5, 0});  // stuck away from home
  ASSERT_EQ(r.final_status.state, ExplorationState::kFailed) << joined(r.events);
  EXPECT_EQ(r.final_status.status, ExplorationStatusCode::kFailed);
  EXPECT_NE(r.final_status.reason.find("no progress"), std::string::npos) << r.final_status.reason;
  EXPECT_NEAR(r.end_s, 15.0, 0.5);
  EXPECT_FALSE(ex.set_aside().empty());
}

TEST(Exploration, FailsWhenHomeIsUnreachable) {
  ExplorationParams p;
  p.max_home_plan_failures = 3;
  PathPlanner planner = [](const Pose2D& s, const Pose2D& g, const OccupancyGrid& m) {
    if (std::hypot(g.x, g.y) < 1e-9) return PathQueryResult{false, {}, "home is walled off"};
    return test::grid_planner(s, g, m);
  };
  const TruthWorld world = room_with_inner_wall();
  Exploration ex(p, planner);
  const LoopRun r = explore(world, ex);
  ASSERT_EQ(r.final_status.state, ExplorationState::kFailed) << joined(r.events);
  EXPECT_NE(r.final_status.reason.find("unreachable"), std::string::npos) << r.final_status.reason;
  EXPECT_EQ(r.states[r.states.size() - 2], ExplorationState::kReturningHome);
}

TEST(Exploration, GapNarrowerThanTheRobotIsRetiredAndExplorationCompletes) {
  // A side room on the right behind a 10 cm slit in the wall: seen through the slit, never reachable.
  const TruthWorld world = make_world(5.0, 3.0, -0.75, -1.5, [](double x, double y) {
    const bool outside = x < -0.45 || x > 3.55 || y < -0.95 || y > 0.95;
    const bool border = !outside && (x < -0.4 || x > 3.5 || y < -0.9 || y > 0.9);
    const bool divider = x > 1.5 && x < 1.6 && !(y > 0.0 && y < 0.1);
    return outside || border || divider;
  });
  ExplorationParams p;
  Exploration ex(p, grid_planner());
  const LoopRun r = explore(world, ex);
  ASSERT_EQ(r.final_status.state, ExplorationState::kCompleted) << joined(r.events);
  EXPECT_LE(distance(r.final_pose, Pose2D{}), p.home_tolerance_m);
  // Whatever was set aside near the slit was retried at most max_attempts times.
  for (const SetAsideGoal& e : ex.set_aside()) EXPECT_LE(e.attempts, p.max_attempts);
  EXPECT_LT(r.end_s, 200.0);
}

TEST(Exploration, FrontierThatStaysAfterItsGoalIsReachedIsSetAside) {
  // A patch the sensor never maps (a black carpet, a glass table): its frontier stays when its goal is
  // reached, so it is set aside rather than visited forever.
  const TruthWorld world = room_with_inner_wall();
  auto mapper = [&world](const Pose2D& pose, OccupancyGrid* map) {
    world.reveal(pose, map);
    const GridGeometry& g = map->geometry();
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const double wx = g.cell_center_x(x), wy = g.cell_center_y(y);
        if (wx > 0.3 && wx < 0.7 && wy > -0.7 && wy < -0.3) (*map)(x, y) = 0;
      }
  };
  ExplorationParams p;
  Exploration ex(p, grid_planner());
  const LoopRun r = explore(world, ex, 400.0, 0.4, mapper);
  ASSERT_EQ(r.final_status.state, ExplorationState::kCompleted) << joined(r.events);
  ASSERT_FALSE(ex.set_aside().empty());
  bool found = false;
  for (const SetAsideGoal& e : ex.set_aside()) {
    found |= e.frontier_x > 0.2 && e.frontier_x < 0.8 && e.frontier_y > -0.8 && e.frontier_y < -0.2;
    EXPECT_LE(e.attempts, p.max_attempts);
  }
  EXPECT_TRUE(found) << joined(r.events);
}

// Scripted maps for the goal-switching and replanning cases: a free room 3 m x 1.5 m, walls all round
// except an opening on the right onto unknown space (and, with left_opening, one on the left).
// 5 m x 1.5 m grid, origin (-1.5, -0.75): the robot at (0, 0) is cell (30, 15); the room spans cells 10..79.
OccupancyGrid corridor_map(bool left_opening, bool block) {
  std::vector<std::string> rows;
  const int w = 100, h = 30;
  for (int y = 0; y < h; ++y) {
    std::string r(w, '?');
    for (int x = 10; x < 80; ++x) r[x] = (y == 0 || y == h - 1 || (x == 10 && !(left_opening && y >= 10 && y < 20))) ? '#' : '.';
    rows.push_back(r);
  }
  if (block) {
    for (int y = 10; y < 20; ++y) rows[y][50] = '#';  // a wall across the way, at x = 1.0 m
  }
  return test::grid_from_rows(rows, 0.05, -1.5, -0.75);
}

TEST(Exploration, GoalDoesNotSwitchBeforeItIsReached) {
  ExplorationParams p;
  Exploration ex(p, grid_planner());
  const Pose2D pose{0, 0, 0};
  const OccupancyGrid a = corridor_map(false, false);
  ExplorationStep s = ex.update(at(0), &pose, &a);
  ASSERT_EQ(s.status.state, ExplorationState::kExploringMap);
  ASSERT_TRUE(s.publish_path);
  const Pose2D goal = ex.goal();
  EXPECT_GT(goal.x, 2.0);  // the opening on the right
  // A closer frontier appears on the left; the current target is still there: keep going.
  const OccupancyGrid b = corridor_map(true, false);
  const Pose2D moved{0.3, 0, 0};
  s = ex.update(at(0.5), &moved, &b);
  EXPECT_FALSE(s.publish_path) << joined(s.events);
  EXPECT_NEAR(ex.goal().x, goal.x, 1e-9);
  EXPECT_NEAR(ex.goal().y, goal.y, 1e-9);

  // With a switch margin, the much cheaper frontier wins.
  p.switch_margin_m = 0.5;
  Exploration ex2(p, grid_planner());
  ex2.update(at(0), &pose, &a);
  s = ex2.update(at(0.5), &moved, &b);
  EXPECT_TRUE(s.publish_path);
  EXPECT_LT(ex2.goal().x, -0.5);
}

TEST(Exploration, ReplansWhenTheMapChangesUnderThePath) {
  Exploration ex(ExplorationParams{}, grid_planner());
  const Pose2D pose{0, 0, 0};
  const OccupancyGrid a = corridor_map(false, false);
  ExplorationStep s = ex.update(at(0), &pose, &a);
  ASSERT_TRUE(s.publish_path);
  const Pose2D goal = ex.goal();
  const OccupancyGrid blocked = corridor_map(false, true);
  s = ex.update(at(0.2), &pose, &blocked);
  ASSERT_TRUE(s.publish_path) << joined(s.events);
  EXPECT_NEAR(ex.goal().x, goal.x, 1e-9);  // same goal, new path around the wall
  bool replanned = false;
  for (const auto& e : s.events) replanned |= e.find("map changed under the path") != std::string::npos;
  EXPECT_TRUE(replanned) << joined(s.events);
  // The new path keeps clear of the new wall (cells x = 50, rows 10..19: x in [1.0, 1.05), y in [-0.25, 0.25)).
  for (const Pose2D& q : s.path) EXPECT_FALSE(q.x > 0.95 && q.x < 1.1 && q.y > -0.3 && q.y < 0.3) << q.x << " " << q.y;
}

TEST(Exploration, SaysSoWhenDriftPutsTheRobotInAnObstacleMargin) {
  Exploration ex(ExplorationParams{}, grid_planner());
  const Pose2D pose{0, -0.725 + 0.06, 0};  // in the cell 5 cm from the bottom wall cells
  const OccupancyGrid a = corridor_map(false, false);
  const ExplorationStep s = ex.update(at(0), &pose, &a);
  int said = 0;
  for (const auto& e : s.events) said += e.find("obstacle margin") != std::string::npos;
  EXPECT_EQ(said, 1) << joined(s.events);
  EXPECT_TRUE(ex.frontiers().reach.start_adjusted);
  EXPECT_TRUE(s.publish_path);  // it still explores (the planner plans out of the margin)
  const ExplorationStep s2 = ex.update(at(0.2), &pose, &a);
  for (const auto& e : s2.events) EXPECT_EQ(e.find("obstacle margin"), std::string::npos);  // said once
}

TEST(Exploration, PlannerFailureSetsTheFrontierAsideAndTriesTheNext) {
  int calls = 0;
  PathPlanner planner = [&calls](const Pose2D& s, const Pose2D& g, const OccupancyGrid& m) {
    ++calls;
    if (g.x < 0.0) return PathQueryResult{false, {}, "test: no path to the left"};
    return test::grid_planner(s, g, m);
  };
  Exploration ex(ExplorationParams{}, planner);
  const Pose2D pose{-0.5, 0, 0};  // nearer the left opening: it is tried first
  const OccupancyGrid b = corridor_map(true, false);
  const ExplorationStep s = ex.update(at(0), &pose, &b);
  ASSERT_TRUE(s.publish_path) << joined(s.events);
  EXPECT_GT(ex.goal().x, 2.0);
  EXPECT_EQ(calls, 2);
  ASSERT_EQ(ex.set_aside().size(), 1u);
  EXPECT_LT(ex.set_aside()[0].goal_x, 0.0);
}

TEST(Exploration, ARestartedMachineResumesAndCompletes) {
  // The motion planner restarted mid-exploration: a fresh machine with the map so far goes on from there.
  const TruthWorld world = room_with_inner_wall();
  OccupancyGrid map(world.truth.geometry());
  world.reveal({0, 0, 0}, &map);
  world.reveal({0.8, 0.5, 0}, &map);
  Exploration ex(ExplorationParams{}, grid_planner());
  Pose2D pose{0.8, 0.5, 0};
  test::Follower follower;
  std::vector<ExplorationState> states{ex.state()};
  for (double t = 0; t < 400 && !ex.finished(); t += 0.1) {
    pose = follower.step(pose, 0.04);
    world.reveal(pose, &map);
    const ExplorationStep s = ex.update(at(t), &pose, &map);
    if (s.publish_path) follower.set_path(s.path);
    if (s.status.state != states.back()) states.push_back(s.status.state);
  }
  EXPECT_EQ(ex.state(), ExplorationState::kCompleted);
  EXPECT_EQ(states[1], ExplorationState::kExploringMap);
  EXPECT_LE(distance(pose, Pose2D{}), ExplorationParams{}.home_tolerance_m);
}

TEST(Exploration, StatusNamesMatchBotlab) {
  EXPECT_STREQ(to_string(ExplorationState::kInitializing), "INITIALIZING");
  EXPECT_STREQ(to_string(ExplorationState::kCompleted), "COMPLETED_EXPLORATION");
  EXPECT_EQ(static_cast<int>(ExplorationState::kFailed), 4);
  EXPECT_EQ(static_cast<int>(ExplorationStatusCode::kFailed), 2);
}

}  // namespace
}  // namespace botlab

#include "planning/exploration_status_msg.hpp"

namespace botlab {
namespace {

TEST(ExplorationStatusMsg, CarriesTheBotlabConstants) {
  ExplorationStatus s;
  s.utime = 42;
  s.state = ExplorationState::kReturningHome;
  s.status = ExplorationStatusCode::kInProgress;
  exploration_status_t m = exploration_status_to_msg(s, 7);
  EXPECT_EQ(m.state, static_cast<int>(exploration_status_t::STATE_RETURNING_HOME));
  EXPECT_EQ(m.status, static_cast<int>(exploration_status_t::STATUS_IN_PROGRESS));
  EXPECT_EQ(m.team_number, 7);
  EXPECT_FALSE(m.has_target);
  s.state = ExplorationState::kCompleted;
  s.status = ExplorationStatusCode::kComplete;
  m = exploration_status_to_msg(s);
  EXPECT_EQ(m.state, static_cast<int>(exploration_status_t::STATE_COMPLETED_EXPLORATION));
  EXPECT_EQ(m.status, static_cast<int>(exploration_status_t::STATUS_COMPLETE));
  s.state = ExplorationState::kFailed;
  s.status = ExplorationStatusCode::kFailed;
  m = exploration_status_to_msg(s);
  EXPECT_EQ(m.state, static_cast<int>(exploration_status_t::STATE_FAILED_EXPLORATION));
  EXPECT_EQ(m.status, static_cast<int>(exploration_status_t::STATUS_FAILED));
  s.state = ExplorationState::kExploringMap;
  s.has_target = true;
  s.target_x = 1.5;
  m = exploration_status_to_msg(s);
  EXPECT_EQ(m.state, static_cast<int>(exploration_status_t::STATE_EXPLORING_MAP));
  EXPECT_TRUE(m.has_target);
  EXPECT_FLOAT_EQ(m.target_x, 1.5f);
}

}  // namespace
}  // namespace botlab
