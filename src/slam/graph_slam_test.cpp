#include "slam/graph_slam.hpp"
#include "slam/scan_match_slam.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tools/relations_error.hpp"

namespace botlab {
namespace {

// A 14 m x 10 m hall with a central block and a few pillars; the robot drives twice around the block.
struct Seg {
  double x0, y0, x1, y1;
};
std::vector<Seg> world() {
  std::vector<Seg> s = {{-7, -5, 7, -5}, {7, -5, 7, 5}, {7, 5, -7, 5}, {-7, 5, -7, -5},
                        {-3, -1.5, 3, -1.5}, {3, -1.5, 3, 1.5}, {3, 1.5, -3, 1.5}, {-3, 1.5, -3, -1.5}};
  const double pillars[][2] = {{-5.5, 3.8}, {5.2, -3.6}, {0.5, 4.2}, {-1.0, -4.0}, {5.8, 3.0}};
  for (const auto& p : pillars) {
    const double h = 0.2;
    s.push_back({p[0] - h, p[1] - h, p[0] + h, p[1] - h});
    s.push_back({p[0] + h, p[1] - h, p[0] + h, p[1] + h});
    s.push_back({p[0] + h, p[1] + h, p[0] - h, p[1] + h});
    s.push_back({p[0] - h, p[1] + h, p[0] - h, p[1] - h});
  }
  return s;
}

LaserScan simulate(const std::vector<Seg>& w, const Pose2D& pose, int64_t utime, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  LaserScan scan;
  scan.utime = utime;
  const int beams = 180;
  for (int b = 0; b < beams; ++b) {
    const double theta = 2 * kPi * b / beams;  // clockwise: the beam points along pose.theta - theta
    const double a = pose.theta - theta;
    const double dx = std::cos(a), dy = std::sin(a);
    double best = 1e9;
    for (const auto& s : w) {
      const double ex = s.x1 - s.x0, ey = s.y1 - s.y0, den = dx * ey - dy * ex;
      if (std::fabs(den) < 1e-12) continue;
      const double qx = s.x0 - pose.x, qy = s.y0 - pose.y;
      const double t = (qx * ey - qy * ex) / den, u = (qx * dy - qy * dx) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    scan.ranges.push_back(best < 15 ? static_cast<float>(best + noise(rng)) : 0.0f);
    scan.thetas.push_back(static_cast<float>(theta));
    scan.times.push_back(utime);
  }
  return scan;
}

// Twice around the block at 1.7 m from it: turns on the spot and straight legs, with odometry that
// over-turns by 4% and drifts.
void drive_loop(std::mt19937& rng, std::vector<TimedPose>* truth_out, std::vector<TimedPose>* odom_out) {
  std::normal_distribution<double> n(0.0, 1.0);
  // Waypoints of a rectangle around the block at distance 1.7 m from it, driven twice.
  const std::vector<std::pair<double, double>> corners = {{-4.7, -3.2}, {4.7, -3.2}, {4.7, 3.2}, {-4.7, 3.2}};
  std::vector<TimedPose> truth, odom;
  Pose2D p{-4.7, -3.2, 0}, o = p;
  int64_t t = 1000000;
  const double step = 0.1;
  for (int lap = 0; lap < 2; ++lap) {
    for (int c = 0; c < 4; ++c) {
      const auto& goal = corners[(c + 1) % 4];
      const double heading = std::atan2(goal.second - p.y, goal.first - p.x);
      // Turn on the spot, then drive straight.
      while (std::fabs(angle_diff(heading, p.theta)) > 1e-9) {
        const double d = std::clamp(angle_diff(heading, p.theta), -0.15, 0.15);
        const Pose2D z{0, 0, d};
        p = compose(p, z);
        o = compose(o, {0.002 * n(rng), 0.002 * n(rng), d * 1.04 + 0.003 * n(rng)});  // 4% turn bias
        truth.push_back({t, p});
        odom.push_back({t, o});
        t += 100000;
      }
      while (std::hypot(goal.first - p.x, goal.second - p.y) > 1e-6) {
        const double d = std::min(step, std::hypot(goal.first - p.x, goal.second - p.y));
        p = compose(p, {d, 0, 0});
        o = compose(o, {d * 1.02 + 0.005 * n(rng), 0.003 * n(rng), 0.004 * n(rng) + 0.002});
        truth.push_back({t, p});
        odom.push_back({t, o});
        t += 100000;
      }
    }
  }
  *truth_out = truth;
  *odom_out = odom;
}

TEST(GraphSlam, BeatsDriftingOdometryOnASyntheticLoop) {
  const auto w = world();
  std::mt19937 rng(11);
  std::vector<TimedPose> truth, odom;
  drive_loop(rng, &truth, &odom);
  GraphSlam slam;
  for (std::size_t i = 0; i < truth.size(); ++i)
    slam.add_scan(simulate(w, truth[i].pose, truth[i].utime, rng), odom[i].pose, odom[i].pose);
  slam.finish();
  const auto est = slam.trajectory();
  ASSERT_EQ(est.size(), truth.size());
  EXPECT_GT(slam.stats().loop_closures, 0);

  // Relations between scans 1-20 steps apart and across the loop (as the Intel benchmark has).
  std::vector<Relation> rels;
  for (std::size_t i = 0; i + 20 < truth.size(); i += 5)
    rels.push_back({truth[i].utime, truth[i + 20].utime, relative(truth[i].pose, truth[i + 20].pose), 0});
  for (std::size_t i = 0; i + truth.size() / 2 < truth.size(); i += 10) {
    const std::size_t j = i + truth.size() / 2;
    rels.push_back({truth[i].utime, truth[j].utime, relative(truth[i].pose, truth[j].pose), 0});
  }
  const auto e_odom = relations_error(odom, rels), e_slam = relations_error(est, rels);
  EXPECT_EQ(e_slam.missing, 0);
  EXPECT_LT(e_slam.trans_mean_m, 0.5 * e_odom.trans_mean_m)
      << "slam " << e_slam.trans_mean_m << " odom " << e_odom.trans_mean_m;
  EXPECT_LT(e_slam.trans_mean_m, 0.05);
}

namespace {

MappingParams growing_mapper() {
  MappingParams mp;
  mp.max_range_m = 15.0f;
  mp.grow_block_m = 5.0;
  return mp;
}

OccupancyGrid empty_map() {
  GridGeometry g;
  g.meters_per_cell = 0.05;
  return OccupancyGrid(g);
}

}  // namespace

TEST(ScanMatchSlam, PosesInTheMapFrameAndAMapRebuiltAtTheOptimisedGraph) {
  const auto w = world();
  std::mt19937 rng(11);
  std::vector<TimedPose> truth, odom;
  drive_loop(rng, &truth, &odom);
  // The map frame is the truth's: the graph's first node at the true start pose.
  ScanMatchSlam sm(GraphSlamParams{}, growing_mapper(), truth[0].pose, empty_map());
  int optimized = 0, changed = 0;
  double max_err = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    MappingStats ms;
    const ScanMatchSlamStep step =
        sm.add_scan(simulate(w, truth[i].pose, truth[i].utime, rng), odom[i].pose, odom[i].pose, &ms);
    optimized += step.optimized;
    changed += step.map_changed;
    max_err = std::max(max_err, distance(step.pose, truth[i].pose));
  }
  EXPECT_GT(changed, optimized);  // new nodes are mapped as they come
  EXPECT_LT(changed, static_cast<int>(truth.size()));  // but only node scans
  EXPECT_LT(max_err, 0.3);
  // The final optimisation (a graph never optimised is optimised at the end) changes the map.
  const bool changed_at_finish = sm.finish();
  EXPECT_TRUE(optimized > 0 || changed_at_finish);
  EXPECT_EQ(optimized + changed_at_finish, sm.graph_slam().stats().optimizations);
  const auto traj = sm.optimized_trajectory();
  ASSERT_EQ(traj.size(), truth.size());
  double sum = 0;
  for (std::size_t i = 0; i < traj.size(); ++i) {
    EXPECT_EQ(traj[i].utime, truth[i].utime);  // instantaneous scans: the end time is the utime
    sum += distance(traj[i].pose, truth[i].pose);
  }
  EXPECT_LT(sum / static_cast<double>(traj.size()), 0.1);
  // The east wall in the map frame, free space in front of it.
  const OccupancyGrid& map = sm.map();
  const CellIndex c = map.geometry().world_to_cell(6.99, 0.0);
  int occupied = 0;
  for (int dx = -2; dx <= 2; ++dx) occupied += map.value_or_unknown(c.x + dx, c.y) > 0;
  EXPECT_GT(occupied, 0);
  EXPECT_LT(map.value_or_unknown(c.x - 10, c.y), 0);
}

TEST(ScanMatchSlam, TheMapIsTheSameWhenAskedForAfterEveryScanOrOnlyAtTheEnd) {
  const auto w = world();
  std::vector<TimedPose> truth, odom;
  {
    std::mt19937 rng(5);
    drive_loop(rng, &truth, &odom);
  }
  // Two runs on the same scans: one reads the map after every scan (a live robot publishing it), the
  // other only at the end (an offline run); the same scans, so the same graph.
  GraphSlamParams gp;
  gp.loop.optimize_every_closures = 1;  // optimisations often, each moving the nodes
  ScanMatchSlam every(gp, growing_mapper(), truth[0].pose, empty_map());
  ScanMatchSlam at_end(gp, growing_mapper(), truth[0].pose, empty_map());
  std::mt19937 rng(17);
  int optimized = 0, checked = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const LaserScan scan = simulate(w, truth[i].pose, truth[i].utime, rng);
    MappingStats ms;
    optimized += every.add_scan(scan, odom[i].pose, odom[i].pose, &ms).optimized;
    at_end.add_scan(scan, odom[i].pose, odom[i].pose, &ms);
    const OccupancyGrid& m = every.map();
    // Now and then the other is asked too, mid-run, after an optimisation and not.
    if (i % 97 == 0) {
      EXPECT_TRUE(at_end.map() == m) << "scan " << i;
      ++checked;
    }
  }
  every.finish();
  at_end.finish();
  EXPECT_GT(optimized, 1);  // the runs did rebuild between the checks
  EXPECT_GT(checked, 2);
  EXPECT_TRUE(at_end.map() == every.map());
}

TEST(GraphSlam, EndTrajectoryIsTheStartPoseMovedByTheScansOdometry) {
  GraphSlam slam;
  std::mt19937 rng(3);
  LaserScan scan = simulate(world(), {0, 3, 0}, 1000000, rng);
  for (std::size_t i = 0; i < scan.times.size(); ++i) scan.times[i] = 1000000 + 1000 * static_cast<int64_t>(i);
  slam.add_scan(scan, {0, 0, 0}, {0.05, 0, 0.01});
  Pose2D latest;
  ASSERT_TRUE(slam.latest_end_pose(&latest));
  const auto start = slam.trajectory(), end = slam.end_trajectory();
  ASSERT_EQ(end.size(), 1u);
  EXPECT_EQ(end[0].utime, scan.end_utime());
  EXPECT_NEAR(distance(compose(start[0].pose, Pose2D{0.05, 0, 0.01}), end[0].pose), 0.0, 1e-9);
  EXPECT_NEAR(distance(latest, end[0].pose), 0.0, 1e-9);
}

TEST(GraphSlam, EmptyAndSingleScan) {
  GraphSlam slam;
  slam.finish();
  EXPECT_TRUE(slam.trajectory().empty());
  std::mt19937 rng(1);
  slam.add_scan(simulate(world(), {0, 3, 0}, 5, rng), {}, {});
  slam.finish();
  ASSERT_EQ(slam.trajectory().size(), 1u);
  EXPECT_EQ(slam.trajectory()[0].utime, 5);
}

}  // namespace
}  // namespace botlab
