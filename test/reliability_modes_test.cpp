// The failure modes users of peer systems report that the exploration tests do not
// already cover (those cover: unreachable gap retired, goal not switching, goal not inside an obstacle,
// start in an obstacle margin):
//   - a frontier goal inside the robot (set aside, not chased forever), and no frontier left at the end;
//   - paths through unknown space when unknown is blocked (A* and the motion planner's pruned path);
//   - localization that diverges after re-initialisation near the truth;
//   - pose jumps during turns in place;
//   - maps smeared by fast rotation (scan skew);
//   - a way to tell that localization is lost (FilterQuality).
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "planning/astar.hpp"
#include "planning/exploration.hpp"
#include "planning/exploration_test_util.hpp"
#include "planning/frontiers.hpp"
#include "planning/motion_planner.hpp"
#include "reliability_sim.hpp"
#include "slam/map_metrics.hpp"
#include "slam/mapping.hpp"

using namespace botlab;
using namespace botlab_test;

namespace {

constexpr double kMeanTarget = 0.03, kMaxTarget = 0.10;

// A random 40 x 40 map at 5 cm: free, with random occupied blobs and random unknown blobs.
OccupancyGrid random_map(uint32_t seed) {
  std::mt19937 rng(seed);
  OccupancyGrid m = OccupancyGrid::centered(2.0, 2.0, 0.05);
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) m(x, y) = -100;
  std::uniform_int_distribution<int> pos(0, m.width() - 1), size(1, 6), kind(0, 2);
  for (int b = 0; b < 25; ++b) {
    const int x0 = pos(rng), y0 = pos(rng), w = size(rng), h = size(rng);
    const int8_t v = kind(rng) == 0 ? 100 : 0;  // one blob in three occupied, the others unknown
    for (int y = y0; y < std::min(m.height(), y0 + h); ++y)
      for (int x = x0; x < std::min(m.width(), x0 + w); ++x) m(x, y) = v;
  }
  return m;
}

}  // namespace

// Property: with unknown_is_blocked, no A* path cell is unknown, and the motion planner's pruned
// segments cross no unknown cell either; with unknown free, some paths do cross unknown (the maps
// really make the difference).
TEST(FailureModes, NoPathThroughUnknownWhenUnknownIsBlocked) {
  int found = 0, found_free = 0, free_through_unknown = 0;
  for (uint32_t seed = 1; seed <= 60; ++seed) {
    const OccupancyGrid m = random_map(seed);
    const GridGeometry& g = m.geometry();
    std::mt19937 rng(seed * 7919u);
    std::uniform_real_distribution<double> coord(-0.95, 0.95);
    MotionPlannerParams mpp;
    mpp.astar.robot_radius_m = 0.05;
    MotionPlanner mp(mpp);
    mp.on_map(m);
    AStarParams free_params = mpp.astar;
    free_params.unknown_is_blocked = false;
    AStarPlanner free_planner(free_params);
    free_planner.set_map(m);
    for (int q = 0; q < 10; ++q) {
      const Pose2D s{coord(rng), coord(rng), 0.0}, goal{coord(rng), coord(rng), 0.0};
      const CellIndex sc = g.world_to_cell(s.x, s.y);
      if (m(sc.x, sc.y) == 0) continue;  // a start in unknown space is recovered, not planned through
      const PlannedPath p = mp.plan_between(s, goal);
      if (p.result.found()) {
        ++found;
        for (const CellIndex& c : p.result.cells) ASSERT_NE(m(c.x, c.y), 0) << "seed " << seed << " query " << q;
        // A recovered start's first leg (from a start inside a margin to the nearest safe cell) is not
        // a planned segment: it is left unchecked by design (MotionPlannerParams::default_astar).
        for (std::size_t i = p.result.start_recovered ? 2 : 1; i < p.poses.size(); ++i)
          for (double a = 0; a <= 1.0; a += 0.02) {
            const Pose2D pt = interpolate(p.poses[i - 1], p.poses[i], a);
            const CellIndex c = g.world_to_cell(pt.x, pt.y);
            ASSERT_TRUE(g.contains(c.x, c.y));
            ASSERT_NE(m(c.x, c.y), 0) << "pruned segment " << i << " crosses unknown, seed " << seed << " query " << q;
          }
      }
      const PlanResult pf = free_planner.plan(s.x, s.y, goal.x, goal.y);
      if (pf.found()) {
        ++found_free;
        bool unknown = false;
        for (const CellIndex& c : pf.cells) unknown = unknown || m(c.x, c.y) == 0;
        free_through_unknown += unknown;
      }
    }
  }
  std::printf("unknown blocked: %d paths found, none through unknown; unknown free: %d found, %d through unknown\n",
              found, found_free, free_through_unknown);
  EXPECT_GT(found, 100);
  EXPECT_GT(free_through_unknown, 20);
}

// Re-initialising the filter near the truth mid-run (a user resetting the pose) must not make it diverge.
TEST(FailureModes, LocalizationStaysConvergedAfterReinitialisation) {
  SimRun run;
  ParticleFilter pf = make_filter(run);
  int index = 0;
  double max_e = 0, sum_e = 0;
  int n = 0;
  SimScan s;
  while (run.next(&s)) {
    if (index == 80 || index == 160 || index == 240) {
      // The user's guess: 4 cm and 3 degrees off the truth.
      pf.initialize_at(compose(s.true_end.pose, Pose2D{0.04, -0.02, deg2rad(3.0)}));
    }
    ASSERT_TRUE(feed(run, &pf, s));
    const double e = pos_error(pf.estimate(), s);
    sum_e += e;
    max_e = std::max(max_e, e);
    ++n;
    ++index;
  }
  ASSERT_GT(index, 240);
  std::printf("re-initialised 3 times near the truth: mean %.4f m, max %.4f m over %d scans\n", sum_e / n, max_e, n);
  EXPECT_LE(sum_e / n, kMeanTarget);
  EXPECT_LE(max_e, kMaxTarget);
}

// Turning in place: successive estimates must not jump (a filter that explains a rotation by a
// translation, or a cloud that splits, shows as a jump of several cm from one scan to the next).
TEST(FailureModes, NoPoseJumpsDuringTurnsInPlace) {
  SimRunParams p;
  p.route_text =
      "wait 1\ngoto 0.1 0.8\nturn_rate 2.5\n"
      "repeat 3\nturn 90\nturn 180\nturn -90\nturn 0\nend\nturn 180\nturn 0\nwait 1\n";
  SimRun run(p);
  ParticleFilter pf = make_filter(run);
  std::optional<Pose2D> prev_est, prev_truth;
  double max_jump = 0, max_e = 0;
  int turning_scans = 0;
  SimScan s;
  while (run.next(&s)) {
    ASSERT_TRUE(feed(run, &pf, s));
    const Pose2D truth = s.true_end.pose;
    max_e = std::max(max_e, pos_error(pf.estimate(), s));
    if (prev_est && distance(*prev_truth, truth) < 0.005 && std::fabs(angle_diff(truth.theta, prev_truth->theta)) > 0.1) {
      ++turning_scans;  // the robot turned in place during this scan
      max_jump = std::max(max_jump, distance(*prev_est, pf.estimate()));
    }
    prev_est = pf.estimate();
    prev_truth = truth;
  }
  ASSERT_FALSE(run.failed());
  std::printf("turns in place: %d turning scans, largest step of the estimate %.4f m, max error %.4f m\n",
              turning_scans, max_jump, max_e);
  EXPECT_GT(turning_scans, 30);
  EXPECT_LE(max_jump, 0.05);
  EXPECT_LE(max_e, kMaxTarget);
}

namespace {

// Maps scans of a robot standing or spinning at (x, y) with the true poses; skew = false ignores the
// motion during a scan (the whole scan taken at its end pose).
double spin_map_correlation(double w, bool skew, int scans) {
  const World world = load_world(world_path("obstacle.world"));
  SimParams sp = SimRun::sim_params(5);
  sp.start_pose = Pose2D{0.1, 0.8, 0.0};
  MbotSim sim(world, sp);
  sim.set_command(0.0, w);
  sim.step(1.0);  // up to speed
  sim.take_outputs();
  OccupancyGrid map = OccupancyGrid::centered(10.0, 10.0, 0.05);
  Mapper mapper;
  int used = 0;
  while (used < scans) {
    sim.step(0.1);
    for (const SimScan& s : sim.take_outputs().scans) {
      if (used >= scans) break;
      mapper.update(s.scan, skew ? s.true_start.pose : s.true_end.pose, s.true_end.pose, &map);
      ++used;
    }
  }
  return map_correlation(map, world.ground_truth());
}

}  // namespace

TEST(FailureModes, FastRotationDoesNotSmearTheMap) {
  constexpr int kScans = 40;
  const double still = spin_map_correlation(0.0, true, kScans);
  const double spin = spin_map_correlation(2.5, true, kScans);
  const double spin_ignored = spin_map_correlation(2.5, false, kScans);
  std::printf("map correlation, %d scans from one spot: still %.3f; spinning 2.5 rad/s %.3f with the moving laser "
              "scan, %.3f ignoring the skew\n",
              kScans, still, spin, spin_ignored);
  EXPECT_GE(spin, still - 0.05);
  EXPECT_GE(spin - spin_ignored, 0.15);
}

// The quality figure tells tracking from lost: while tracking the best particle scores above the lost
// threshold; with the filter re-initialised 1 m / 90 degrees off (no injection) it says lost.
TEST(FailureModes, QualityTellsThatLocalizationIsLost) {
  SimRun run;
  ParticleFilter pf = make_filter(run);
  const double threshold = pf.params().lost_log_likelihood_per_beam;
  int index = 0, tracking = 0, tracking_lost = 0, kidnapped = 0, kidnapped_lost = 0;
  double min_tracking = 1e9, max_kidnapped = -1e9;
  constexpr int kKidnapAt = 150;
  SimScan s;
  while (run.next(&s) && index < kKidnapAt + 20) {
    if (index == kKidnapAt) pf.initialize_at(compose(s.true_end.pose, Pose2D{0.0, 1.0, deg2rad(90.0)}));
    ASSERT_TRUE(feed(run, &pf, s));
    const FilterQuality& q = pf.quality();
    if (!q.updated) {
      ++index;
      continue;
    }
    if (index < kKidnapAt) {
      ++tracking;
      tracking_lost += q.lost;
      min_tracking = std::min(min_tracking, q.best_log_likelihood_per_beam);
      EXPECT_EQ(q.lost, q.best_log_likelihood_per_beam < threshold);
    } else if (index >= kKidnapAt + 2) {  // the re-initialised cloud has been weighted a couple of times
      ++kidnapped;
      kidnapped_lost += q.lost;
      max_kidnapped = std::max(max_kidnapped, q.best_log_likelihood_per_beam);
      EXPECT_GT(pos_error(pf.estimate(), s), 0.3) << "without injection the filter should still be off";
    }
    ++index;
  }
  std::printf("quality: tracking %d scans, lost on %d, best log-lik/beam >= %.3f; 1 m off %d scans, lost on %d, "
              "best <= %.3f (threshold %.2f)\n",
              tracking, tracking_lost, min_tracking, kidnapped, kidnapped_lost, max_kidnapped, threshold);
  ASSERT_GT(tracking, 100);
  ASSERT_GT(kidnapped, 10);
  EXPECT_EQ(tracking_lost, 0);
  EXPECT_GE(kidnapped_lost, kidnapped * 9 / 10);
}

// A frontier goal inside the robot: the robot starts right beside a patch its sensor never maps (a black
// carpet, a glass table), so the patch's frontier is beside the robot and its goal (kept clear of the
// unknown) falls within the robot's own footprint. Chasing it would "reach" it at once, forever
// (explore_lite's reported loop). The exploration sets it aside, returns home and completes, and when it
// completes no frontier with a goal is left that was not set aside. No goal it targets is inside an
// obstacle or the unknown.
TEST(FailureModes, FrontierGoalInsideTheRobotIsSetAsideNotChasedForever) {
  // A 1.9 m x 1.6 m room around the start on a 5 cm grid (all of it in the sensor's 2 m range); the patch
  // at |x| < 0.3, y > 0.15 against the top wall: its frontier's middle is 0.125 m from the robot.
  GridGeometry g{-0.75, -1.0, 0.05, 50, 40};
  test::TruthWorld world;
  world.truth = OccupancyGrid(g);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const double wx = g.cell_center_x(x), wy = g.cell_center_y(y);
      const bool wall = wx < -0.45 || wx > 1.45 || wy < -0.8 || wy > 0.8;
      world.truth(x, y) = wall ? test::kWallLogOdds : test::kFreeLogOdds;
    }
  const auto in_patch = [](double x, double y) { return std::fabs(x) < 0.3 && y > 0.15 && y < 0.8; };
  // Within 0.1 m of the patch (frontier cells are the free cells beside it).
  const auto near_patch = [](double x, double y) { return std::fabs(x) < 0.4 && y > 0.05 && y < 0.8; };
  const auto sense = [&](const Pose2D& pose, OccupancyGrid* map) {
    world.reveal(pose, map);
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x)
        if (in_patch(g.cell_center_x(x), g.cell_center_y(y))) (*map)(x, y) = 0;
  };
  ExplorationParams ep;
  Exploration ex(ep, [](const Pose2D& s, const Pose2D& goal, const OccupancyGrid& m) {
    return test::grid_planner(s, goal, m);
  });
  OccupancyGrid map(g);
  Pose2D pose;
  sense(pose, &map);
  // The premise: the patch's frontier has its goal within the robot's radius of the robot.
  const FrontierSet fs0 = find_frontiers(map, pose, FrontierParams{});
  bool goal_in_robot = false;
  for (const Frontier& f : fs0.frontiers) {
    std::printf("frontier middle (%.2f, %.2f) %zu cells, goal %d (%.2f, %.2f)\n", f.middle_x, f.middle_y,
                f.cells.size(), f.has_goal, f.goal_x, f.goal_y);
  }
  for (const Frontier& f : fs0.frontiers)
    goal_in_robot |= f.has_goal && near_patch(f.middle_x, f.middle_y) &&
                     std::hypot(f.goal_x - pose.x, f.goal_y - pose.y) <= FrontierParams{}.robot_radius_m;
  ASSERT_TRUE(goal_in_robot) << "the test's premise: a frontier goal inside the robot";

  DistanceFieldParams dp;
  dp.unknown_is_obstacle = true;
  test::Follower follower;
  const int64_t t0 = 1'000'000'000;
  int targets_checked = 0;
  double t = 0.0;
  for (; t <= 300.0 && !ex.finished(); t += 0.1) {
    pose = follower.step(pose, 0.04);
    sense(pose, &map);
    const ExplorationStep s = ex.update(t0 + static_cast<int64_t>(t * 1e6), &pose, &map);
    if (s.publish_path) follower.set_path(s.path);
    for (const std::string& e : s.events) std::printf("%5.1f s  %s\n", t, e.c_str());
    if (ex.has_goal() && ex.state() == ExplorationState::kExploringMap) {
      // Never a goal inside an obstacle (or the unknown): free, and clear of both by the robot's radius.
      const DistanceField dist(map, dp);
      const CellIndex c = g.world_to_cell(ex.goal().x, ex.goal().y);
      ASSERT_TRUE(g.contains(c));
      EXPECT_LT(map(c.x, c.y), 0) << "goal (" << ex.goal().x << ", " << ex.goal().y << ")";
      EXPECT_GE(dist(c.x, c.y), FrontierParams{}.robot_radius_m - 1e-9);
      ++targets_checked;
    }
  }
  ASSERT_EQ(ex.state(), ExplorationState::kCompleted) << ex.status().reason << " after " << t << " s";
  EXPECT_LT(t, 120.0) << "the goal inside the robot should be set aside quickly, not chased";
  bool patch_set_aside = false;
  for (const SetAsideGoal& a : ex.set_aside()) {
    patch_set_aside |= near_patch(a.frontier_x, a.frontier_y);
    EXPECT_LE(a.attempts, ep.max_attempts);
  }
  EXPECT_TRUE(patch_set_aside);
  // Exploration does not stop with frontiers left: every frontier that still has a goal was set aside.
  const FrontierSet fs = find_frontiers(map, pose, FrontierParams{});
  for (const Frontier& f : fs.frontiers) {
    if (!f.has_goal) continue;
    bool aside = false;
    for (const SetAsideGoal& a : ex.set_aside())
      aside |= std::hypot(a.goal_x - f.goal_x, a.goal_y - f.goal_y) <= ep.blacklist_radius_m ||
               std::hypot(a.frontier_x - f.middle_x, a.frontier_y - f.middle_y) <= ep.blacklist_radius_m;
    EXPECT_TRUE(aside) << "frontier at (" << f.middle_x << ", " << f.middle_y << ") left unexplored";
  }
  std::printf("completed after %.1f s, %zu goals set aside, %d target checks\n", t, ex.set_aside().size(),
              targets_checked);
}
