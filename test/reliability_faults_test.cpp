// Faults survived, in-process with the simulator (sim/mbot_sim.hpp) driving the
// obstacle-arena circuit and Monte Carlo localization on the world's ground-truth map:
//   - 20% of the scans dropped: still within the localization targets (mean <= 3 cm, max <= 10 cm);
//   - odometry lost for two seconds: scans without odometry are skipped (the estimate is held), and the
//     filter is back within the targets a few scans after the odometry returns;
//   - kidnapped (the filter re-initialised 1 m / 90 degrees off mid-run; MbotSim cannot teleport):
//     with injection it recovers within kKidnapRecoveryScans scans;
//   - the map changed under a planned path: the motion planner replans around the new box;
//   - slam_main --mapping-only (live) stopped by SIGINT and by SIGTERM writes its outputs and exits 0;
//   - the exploration restarted mid-run (a new Exploration on the current map) resumes toward a frontier.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <thread>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>

#include "common/lcm_subscribe.hpp"
#include "planning/exploration.hpp"
#include "planning/exploration_defaults.hpp"
#include "planning/motion_planner.hpp"
#include "reliability_sim.hpp"
#include "slam/map_file.hpp"
#include "test_process.hpp"

using namespace botlab;
using namespace botlab_test;
namespace fs = std::filesystem;

namespace {

// The localization targets of the localization issue.
constexpr double kMeanTarget = 0.03, kMaxTarget = 0.10;

struct ErrorStats {
  double sum = 0, max = 0;
  int n = 0;
  void add(double e) {
    sum += e;
    max = std::max(max, e);
    ++n;
  }
  double mean() const { return n > 0 ? sum / n : 0.0; }
};

}  // namespace

TEST(FaultsSurvived, TwentyPercentOfScansDroppedLocalizationStaysWithinTheTargets) {
  SimRun run;
  ParticleFilter pf = make_filter(run);
  std::mt19937 rng(11);
  std::bernoulli_distribution drop(0.2);
  ErrorStats err;
  int dropped = 0, used = 0;
  SimScan s;
  while (run.next(&s)) {
    if (drop(rng)) {
      ++dropped;
      continue;
    }
    if (!feed(run, &pf, s)) continue;
    ++used;
    err.add(pos_error(pf.estimate(), s));
  }
  ASSERT_FALSE(run.failed());
  ASSERT_GT(used, 200);
  EXPECT_NEAR(static_cast<double>(dropped) / (dropped + used), 0.2, 0.05);
  std::printf("20%% scans dropped: %d dropped, %d used; error mean %.4f m, max %.4f m\n", dropped, used, err.mean(),
              err.max);
  EXPECT_LE(err.mean(), kMeanTarget);
  EXPECT_LE(err.max, kMaxTarget);
}

TEST(FaultsSurvived, OdometryLostForTwoSecondsScansAreSkippedAndTheTargetsRegained) {
  SimRun run;
  const int64_t t0 = run.sim().utime() + 20'000'000;  // while driving the circuit
  const int64_t t1 = t0 + 2'000'000;
  run.drop_odometry_between(t0, t1);
  ParticleFilter pf = make_filter(run);
  ErrorStats before, gap_held, after;
  int skipped = 0, after_scans = 0;
  double worst_after_recovery = 0.0;
  constexpr int kRecoveryScans = 3;  // scans after the odometry returns before the targets apply again
  SimScan s;
  while (run.next(&s)) {
    const bool fed = feed(run, &pf, s);
    const double e = pos_error(pf.estimate(), s);
    if (!fed) {
      ++skipped;
      gap_held.add(e);  // the held estimate against the moving truth
      continue;
    }
    if (s.scan.end_utime() < t0) {
      before.add(e);
    } else {
      ++after_scans;
      if (after_scans <= kRecoveryScans) worst_after_recovery = std::max(worst_after_recovery, e);
      else after.add(e);
    }
  }
  ASSERT_FALSE(run.failed());
  std::printf("odometry lost 2 s: %d scans skipped (held estimate off by up to %.3f m); first %d scans after: "
              "max %.4f m; then mean %.4f m, max %.4f m over %d scans (before: mean %.4f m)\n",
              skipped, gap_held.max, kRecoveryScans, worst_after_recovery, after.mean(), after.max, after.n,
              before.mean());
  EXPECT_GE(skipped, 9);  // 2 s at 5 Hz, give or take the scans straddling the gap's ends
  EXPECT_GT(gap_held.max, 0.2) << "the robot should have moved while the odometry was lost";
  ASSERT_GT(after.n, 100);
  EXPECT_LE(after.mean(), kMeanTarget);
  EXPECT_LE(after.max, kMaxTarget);
  EXPECT_LE(worst_after_recovery, 0.25);
}

// Scans after the kidnap until the estimate is within 5 cm / 3 degrees and stays within the targets.
constexpr int kKidnapRecoveryScans = 25;  // 5 s at 5 Hz

TEST(FaultsSurvived, KidnappedRobotRecoversWithInjection) {
  SimRun run;
  ParticleFilterParams pp;
  pp.inject = true;
  ParticleFilter pf = make_filter(run, pp);
  constexpr int kKidnapAt = 100;  // scan index (20 s in, while driving)
  int index = 0, recovered_at = -1;
  ErrorStats after;
  SimScan s;
  while (run.next(&s)) {
    if (index == kKidnapAt) {
      const Pose2D truth = s.true_end.pose;
      pf.initialize_at(compose(truth, Pose2D{0.0, 1.0, deg2rad(90.0)}));  // 1 m to its left, turned 90 deg
    }
    ASSERT_TRUE(feed(run, &pf, s));
    const double e = pos_error(pf.estimate(), s), h = heading_error(pf.estimate(), s);
    if (index >= kKidnapAt) {
      if (recovered_at < 0 && e < 0.05 && h < deg2rad(3.0)) recovered_at = index - kKidnapAt;
      if (recovered_at >= 0) after.add(e);
    }
    ++index;
  }
  ASSERT_FALSE(run.failed());
  std::printf("kidnapped 1 m / 90 deg at scan %d: recovered after %d scans; then mean %.4f m, max %.4f m\n",
              kKidnapAt, recovered_at, after.mean(), after.max);
  ASSERT_GE(recovered_at, 0) << "never recovered";
  EXPECT_LE(recovered_at, kKidnapRecoveryScans);
  EXPECT_LE(after.mean(), kMeanTarget);
  EXPECT_LE(after.max, kMaxTarget);
}

namespace {

// Marks an axis-aligned box occupied (+127) in a copy of the map.
OccupancyGrid with_box(OccupancyGrid m, double cx, double cy, double half) {
  const GridGeometry& g = m.geometry();
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      if (std::fabs(g.cell_center_x(x) - cx) <= half && std::fabs(g.cell_center_y(y) - cy) <= half) m(x, y) = 127;
  return m;
}

// Distance from a point to an axis-aligned square (0 inside).
double box_distance(double x, double y, double cx, double cy, double half) {
  const double dx = std::max(0.0, std::fabs(x - cx) - half), dy = std::max(0.0, std::fabs(y - cy) - half);
  return std::hypot(dx, dy);
}

}  // namespace

TEST(FaultsSurvived, MapChangedUnderAPlannedPathReplans) {
  const OccupancyGrid map = load_world(world_path("obstacle.world")).ground_truth();
  MotionPlanner mp;
  EXPECT_FALSE(mp.on_map(map).has_value());
  EXPECT_FALSE(mp.on_pose(Pose2D{0.0, 0.0, 0.0}).has_value());
  const std::optional<PlannedPath> first = mp.set_goal(Pose2D{0.0, 2.75, 0.0});
  ASSERT_TRUE(first.has_value());
  ASSERT_TRUE(first->result.found()) << first->result.message;
  // A box (30 cm) on the middle of the planned cell path.
  const GridGeometry& g = map.geometry();
  const CellIndex mid = first->result.cells[first->result.cells.size() / 2];
  const double bx = g.cell_center_x(mid.x), by = g.cell_center_y(mid.y), half = 0.15;
  const OccupancyGrid changed = with_box(map, bx, by, half);

  const std::optional<PlannedPath> second = mp.on_map(changed);
  ASSERT_TRUE(second.has_value()) << "the planner did not replan when a box appeared on its path";
  EXPECT_EQ(second->reason, PlanReason::kMapChanged);
  ASSERT_TRUE(second->result.found()) << second->result.message;
  const double radius = mp.params().astar.robot_radius_m;
  double closest = 1e9;
  for (const CellIndex& c : second->result.cells)
    closest = std::min(closest, box_distance(g.cell_center_x(c.x), g.cell_center_y(c.y), bx, by, half));
  for (std::size_t i = 1; i < second->poses.size(); ++i)  // the pruned segments too, sampled every cm
    for (double a = 0; a <= 1.0; a += 0.01) {
      const Pose2D p = interpolate(second->poses[i - 1], second->poses[i], a);
      closest = std::min(closest, box_distance(p.x, p.y, bx, by, half));
    }
  std::printf("box at (%.2f, %.2f): the replanned path keeps %.3f m from it (robot radius %.2f m)\n", bx, by, closest,
              radius);
  EXPECT_GT(closest, radius);
  EXPECT_TRUE(mp.rest_of_path_clear());
}

namespace {

// slam_main --mapping-only live on this test's port, fed by lcm-logplayer for a few seconds, then stopped
// by `sig`: it must exit 0 and have written map.map (with the walls seen), map.png and summary.json to --out.
void stop_slam_main_with(int sig, const std::string& port) {
  const std::string log = std::string(BOTLAB_DATA_DIR) + "/obstacle_10mx10m_5cm.log";
  if (!file_exists(log)) GTEST_SKIP() << "no " << log;
  if (!file_exists("/usr/bin/lcm-logplayer")) GTEST_SKIP() << "no /usr/bin/lcm-logplayer";
  const std::string url = "udpm://239.255.76.67:" + port + "?ttl=0";
  const std::string dir = ::testing::TempDir() + "/slam_signal_" + std::to_string(sig);
  fs::remove_all(dir);
  const std::string slam_out = dir + "_stderr.txt";
  ChildProcess slam({botlab_test::bin_path("slam_main"), "--mapping-only", "--pose-channel", "TRUE_POSE", "--lcm-url", url,
                     "--out", dir, "--no-progress"},
                    {}, slam_out);
  ASSERT_TRUE(slam.started());
  ASSERT_TRUE(botlab_test::wait_for_output(slam, slam_out, "Ctrl-C to stop")) << "slam_main never subscribed";
  // The signal comes in the middle of the run, once slam_main has mapped some scans (counted by their
  // SLAM_MAP messages), whatever the machine's speed; the player is stopped there.
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  std::atomic<int> maps{0};
  CheckedSubscriber sub(lcm);
  sub.subscribe<occupancy_grid_t>("SLAM_MAP", [&](const occupancy_grid_t&, const std::string&) { ++maps; });
  std::atomic<bool> stop{false};
  std::thread rx([&] {
    while (!stop) lcm.handleTimeout(50);
  });
  {
    ChildProcess player({"/usr/bin/lcm-logplayer", "--speed=4", "--regexp=^(LIDAR|TRUE_POSE)$", "--lcm-url=" + url, log},
                        {});
    ASSERT_TRUE(player.started());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (maps.load() < 20 && player.alive() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    EXPECT_GE(maps.load(), 20) << "slam_main mapped too few scans before the log ended";
  }
  stop = true;
  rx.join();
  ASSERT_EQ(slam.wait_for(std::chrono::milliseconds(0)), -1) << "slam_main exited before the signal";
  slam.signal(sig);
  EXPECT_EQ(slam.wait_for(std::chrono::seconds(20)), 0) << "slam_main after signal " << sig;
  EXPECT_TRUE(fs::exists(dir + "/map.map")) << dir;
  EXPECT_TRUE(fs::exists(dir + "/summary.json")) << dir;
  EXPECT_TRUE(fs::exists(dir + "/map.png")) << dir;
  ASSERT_TRUE(fs::exists(dir + "/map.map")) << dir;
  // The map holds what was mapped before the signal (walls seen), not an empty grid.
  const OccupancyGrid map = load_map(dir + "/map.map");
  std::size_t occupied = 0;
  for (std::size_t i = 0; i < map.num_cells(); ++i) occupied += map.at_index(i) > 0;
  std::printf("signal %d: exit 0, map.map with %zu occupied cells\n", sig, occupied);
  EXPECT_GT(occupied, 100u);
}

}  // namespace

TEST(FaultsSurvived, SlamMainStoppedBySigintWritesOutputsAndExitsZero) { stop_slam_main_with(SIGINT, "7812"); }
TEST(FaultsSurvived, SlamMainStoppedBySigtermWritesOutputsAndExitsZero) { stop_slam_main_with(SIGTERM, "7813"); }

namespace {

// The obstacle arena as known after exploring its lower part: the ground truth with everything above
// y = 1.6 m unknown (a frontier across the arena).
OccupancyGrid half_explored_arena() {
  OccupancyGrid m = load_world(world_path("obstacle.world")).ground_truth();
  const GridGeometry& g = m.geometry();
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      if (g.cell_center_y(y) > 1.6) m(x, y) = 0;
  return m;
}

PathPlanner astar_planner(MotionPlanner* mp) {
  return [mp](const Pose2D& s, const Pose2D& goal, const OccupancyGrid& m) {
    const PlannedPath p = mp->plan_on(m, s, goal);
    PathQueryResult r;
    r.found = p.result.found();
    r.path = p.poses;
    r.reason = p.result.message;
    return r;
  };
}

// True when some frontier cell of `f` lies within `radius` of (x, y).
bool near_a_frontier(const FrontierSet& f, const GridGeometry& g, double x, double y, double radius) {
  for (const Frontier& fr : f.frontiers)
    for (const CellIndex& c : fr.cells)
      if (std::hypot(g.cell_center_x(c.x) - x, g.cell_center_y(c.y) - y) <= radius) return true;
  return false;
}

}  // namespace

// motion_planner restarted during exploration: the new Exploration, given the current pose and map (the
// SLAM node keeps publishing both), goes straight back to EXPLORING_MAP toward a frontier of that map; it
// does not wait in INITIALIZING for a first map that will never be "first" again, and it does not treat
// the explored part as new.
TEST(FaultsSurvived, ExplorationRestartedMidRunResumesTowardAFrontier) {
  const ExploreSettings settings = default_explore_settings();
  const OccupancyGrid map = half_explored_arena();
  const GridGeometry& g = map.geometry();
  const int64_t t0 = 1'700'000'000'000'000;
  Pose2D pose{0.0, 0.0, 0.0};
  Pose2D first_target;
  {
    MotionPlanner mp(settings.planner);
    Exploration first(settings.exploration, astar_planner(&mp));
    const ExplorationStep s = first.update(t0, &pose, &map);
    ASSERT_EQ(first.state(), ExplorationState::kExploringMap) << s.status.reason;
    ASSERT_TRUE(s.publish_path);
    ASSERT_GE(s.path.size(), 2u);
    first_target = Pose2D{s.status.target_x, s.status.target_y, 0.0};
    pose = interpolate(s.path[0], s.path[1], 0.5);  // the robot drove part of the way; then motion_planner dies
  }
  MotionPlanner mp(settings.planner);  // the restarted process
  Exploration second(settings.exploration, astar_planner(&mp));
  // Poses come first (SLAM_POSE is faster than SLAM_MAP): it waits for a map, saying so.
  ExplorationStep s = second.update(t0 + 30'000'000, &pose, nullptr);
  EXPECT_EQ(second.state(), ExplorationState::kInitializing);
  EXPECT_FALSE(s.status.reason.empty());
  // The next SLAM_MAP (the same map: nothing new was mapped meanwhile) lets it resume.
  s = second.update(t0 + 30'200'000, &pose, &map);
  ASSERT_EQ(second.state(), ExplorationState::kExploringMap) << s.status.reason;
  ASSERT_TRUE(s.status.has_target);
  ASSERT_TRUE(s.publish_path);
  ASSERT_GE(s.path.size(), 2u);
  EXPECT_NEAR(s.path.front().x, pose.x, 0.1);
  EXPECT_NEAR(s.path.front().y, pose.y, 0.1);
  EXPECT_TRUE(near_a_frontier(second.frontiers(), g, s.status.target_x, s.status.target_y, 0.1));
  std::printf("restart at (%.2f, %.2f): first target (%.2f, %.2f), resumed target (%.2f, %.2f), path of %zu poses\n",
              pose.x, pose.y, first_target.x, first_target.y, s.status.target_x, s.status.target_y, s.path.size());
  // Frontiers on this map lie above y = 1.6: the target is the unexplored part, not back at the start.
  EXPECT_GT(s.status.target_y, 1.4);
}
