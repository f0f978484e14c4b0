#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "slam/mcl_test_world.hpp"
#include "slam/sensor_model.hpp"

using namespace botlab;
using namespace botlab::mcltest;

TEST(SensorModel, PerBeamModelFallsWithDistance) {
  SensorModel m;
  EXPECT_GT(m.log_p_at_distance(0.0), m.log_p_at_distance(0.02));
  EXPECT_GT(m.log_p_at_distance(0.02), m.log_p_at_distance(0.1));
  // Far away only the random component is left.
  EXPECT_NEAR(m.log_p_at_distance(5.0), std::log(m.params().z_rand / m.params().max_range_m), 1e-6);
}

TEST(SensorModel, TableIsTheModelOverTheDistanceField) {
  OccupancyGrid g = OccupancyGrid::centered(1.0, 1.0, 0.05);  // 20 x 20
  g(10, 10) = 50;
  SensorModel m;
  m.set_map(g);
  EXPECT_TRUE(m.map_has_obstacles());
  // Signed distances to the obstacle's faces, in cells: centre distance - 0.5 outside, -0.5 inside (the
  // centre of a one-cell obstacle is half a cell behind each of its faces).
  EXPECT_FLOAT_EQ(m.distance_cells_at(10, 10), -0.5f);
  EXPECT_FLOAT_EQ(m.distance_cells_at(11, 10), 0.5f);
  EXPECT_FLOAT_EQ(m.distance_cells_at(13, 14), 4.5f);
  EXPECT_FLOAT_EQ(m.distance_cells_at(0, 19), 10.0f);  // clamped at max_distance (0.5 m)
  EXPECT_NEAR(m.table_at(10, 10), m.log_p_at_distance(0.025), 1e-3);
  EXPECT_NEAR(m.table_at(13, 14), m.log_p_at_distance(0.225), 1e-3);
  EXPECT_NEAR(m.table_at(0, 19), m.log_p_at_distance(1.0), 1e-5);
  // Inside a thick obstacle: minus the distance to the nearest free cell's face.
  for (int y = 2; y <= 8; ++y)
    for (int x = 2; x <= 8; ++x) g(x, y) = 50;  // 7 x 7 cells
  m.set_map(g);
  EXPECT_FLOAT_EQ(m.distance_cells_at(2, 5), -0.5f);
  EXPECT_FLOAT_EQ(m.distance_cells_at(3, 5), -1.5f);
  EXPECT_FLOAT_EQ(m.distance_cells_at(5, 5), -3.5f);
  EXPECT_NEAR(m.table_at(3, 5), m.log_p_at_distance(0.075), 1e-3);
}

// A beam that ends behind a wall's surface is as wrong as one that ends the same distance in front of it.
// (A one-sided field, every end point inside a wall scoring as a hit, gave the likelihood a flat top as
// wide as the wall: full SLAM slid into the walls and drifted 0.27 m in the maze with perfect odometry.)
TEST(SensorModel, EndPointsBehindTheSurfaceScoreLikeThoseInFrontOfIt) {
  OccupancyGrid g = OccupancyGrid::centered(4.0, 4.0, 0.05);
  const GridGeometry& geo = g.geometry();
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) g(x, y) = geo.cell_center_x(x) > 1.0 ? 100 : -100;  // wall face at x = 1
  SensorModel m;
  m.set_map(g);
  LaserScan scan;  // one beam straight ahead, 1 m
  scan.utime = 0;
  scan.ranges = {1.0f};
  scan.thetas = {0.0f};
  scan.times = {0};
  m.prepare_scan(scan, {}, {});
  ASSERT_EQ(m.num_hit_beams(), 1);
  const double on = m.log_likelihood({0.0, 0.1, 0.0});
  for (double d : {0.01, 0.02, 0.04, 0.1}) {
    const double in_front = m.log_likelihood({-d, 0.1, 0.0}), behind = m.log_likelihood({d, 0.1, 0.0});
    EXPECT_LT(behind, on - 0.01) << d;
    EXPECT_NEAR(behind, in_front, 0.02) << d;
  }
  // behind_weight 0: the one-sided field (inside a wall is a perfect hit), for lidars that read long.
  SensorModelParams p;
  p.behind_weight = 0.0;
  SensorModel one_sided(p);
  one_sided.set_map(g);
  one_sided.prepare_scan(scan, {}, {});
  EXPECT_NEAR(one_sided.log_likelihood({0.04, 0.1, 0.0}), one_sided.log_likelihood({0.0, 0.1, 0.0}), 1e-4);
  p.behind_weight = -1.0;
  EXPECT_THROW(SensorModel{p}, std::invalid_argument);
}

// With noisy ranges the likelihood maximum of a scan in a dead-end corridor is the true pose, not a pose
// pulled toward the walls (as a one-sided field does, SensorModelParams::behind_weight).
TEST(SensorModel, TheLikelihoodMaximumInACorridorIsTheTruePose) {
  // A corridor along x, 0.9 m wide between 0.15 m walls, closed 1.5 m ahead of the robot and 4 m behind it.
  const std::vector<Box> boxes = {{-4.0, 0.45, 1.65, 0.6}, {-4.0, -0.6, 1.65, -0.45}, {1.5, -0.6, 1.65, 0.6},
                                  {-4.15, -0.6, -4.0, 0.6}};
  SensorModel m;
  m.set_map(room_map(boxes));
  std::mt19937 rng(11);
  ScanSimParams sp;
  sp.range_noise_m = 0.015;
  const Pose2D truth{0.0, 0.02, 0.0};
  const auto at = [&](double) { return truth; };
  std::vector<LaserScan> scans;
  for (int k = 0; k < 20; ++k) scans.push_back(simulate_scan(boxes, at, 0.0, sp, rng));
  // The summed log-likelihood of all the scans along each axis through the truth (1 mm / 0.5 mrad steps).
  const auto total = [&](const Pose2D& p) {
    double sum = 0.0;
    for (const LaserScan& s : scans) {
      m.prepare_scan(s, p, p);
      sum += m.log_likelihood(p);
    }
    return sum;
  };
  for (int axis = 0; axis < 3; ++axis) {
    const double step = axis < 2 ? 0.001 : 0.0005;
    double best = -1e300, best_off = 0.0;
    for (int i = -40; i <= 40; ++i) {
      Pose2D p = truth;
      (axis == 0 ? p.x : axis == 1 ? p.y : p.theta) += i * step;
      const double l = total(p);
      if (l > best) best = l, best_off = i * step;
    }
    EXPECT_LE(std::fabs(best_off), axis < 2 ? 0.003 : 0.002) << "axis " << axis;
  }
}

TEST(SensorModel, PrefersTheTruePoseOverShiftedAndRotatedOnes) {
  const auto boxes = room();
  SensorModel m;
  m.set_map(room_map(boxes));
  std::mt19937 rng(7);
  for (const Pose2D truth : {Pose2D{0.0, 1.5, 0.3}, Pose2D{-2.0, -1.0, 2.0}, Pose2D{2.2, -0.4, -1.2}}) {
    const auto at = [&](double) { return truth; };
    const LaserScan scan = simulate_scan(boxes, at, 10.0, {}, rng);
    m.prepare_scan(scan, truth, truth);
    EXPECT_GT(m.num_hit_beams(), 250);
    const double best = m.log_likelihood(truth);
    for (double d : {0.03, 0.05, 0.1, 0.3}) {
      for (const Pose2D off : {Pose2D{d, 0, 0}, Pose2D{-d, 0, 0}, Pose2D{0, d, 0}, Pose2D{0, -d, 0}}) {
        EXPECT_LT(m.log_likelihood({truth.x + off.x, truth.y + off.y, truth.theta}), best) << d;
      }
    }
    for (double a : {0.02, 0.05, 0.2}) {
      EXPECT_LT(m.log_likelihood({truth.x, truth.y, truth.theta + a}), best) << a;
      EXPECT_LT(m.log_likelihood({truth.x, truth.y, truth.theta - a}), best) << a;
    }
  }
}

TEST(SensorModel, MovingScanBeatsAStaticScanWhileTurning) {
  const auto boxes = room();
  SensorModel m;
  m.set_map(room_map(boxes));
  std::mt19937 rng(8);
  // Turning at 2 rad/s and driving 0.3 m/s during the 0.2 s revolution.
  const auto truth = [](double t) { return Pose2D{-1.0 + 0.3 * (t - 5.0), 1.0, 0.5 + 2.0 * (t - 5.0)}; };
  const LaserScan scan = simulate_scan(boxes, truth, 5.0, {}, rng);
  const Pose2D start = truth(5.0), end = truth(5.2);
  m.prepare_scan(scan, start, end);
  const double moving = m.log_likelihood(end);
  m.prepare_scan(scan, end, end);
  const double fixed = m.log_likelihood(end);
  EXPECT_GT(moving, fixed + 50.0);
  // Odometry in another frame gives the same beams (only the relative motion is used).
  const Pose2D frame{3.0, -2.0, 1.0};
  m.prepare_scan(scan, compose(frame, start), compose(frame, end));
  EXPECT_NEAR(m.log_likelihood(end), moving, 1e-3);
}

TEST(SensorModel, UpdateMapRecomputesOnlyWhatChangedAndMatchesAFullRebuild) {
  const auto boxes = room();
  OccupancyGrid g = room_map(boxes);
  SensorModel inc;
  inc.set_map(g);
  EXPECT_FALSE(inc.update_map(g));  // nothing changed
  // New obstacle cells and a removed one.
  for (int x = 40; x < 44; ++x) g(x, 150) = 80;
  g(20, 20) = 100;
  g(g.width() / 2, g.height() / 2) = -50;
  EXPECT_TRUE(inc.update_map(g));
  SensorModel full;
  full.set_map(g);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) ASSERT_FLOAT_EQ(inc.table_at(x, y), full.table_at(x, y)) << x << "," << y;
  // A map on another grid is rebuilt whole.
  OccupancyGrid small = OccupancyGrid::centered(2.0, 2.0, 0.05);
  EXPECT_TRUE(inc.update_map(small));
  EXPECT_FALSE(inc.map_has_obstacles());
}

TEST(SensorModel, StrideAndNoReturns) {
  const auto boxes = room();
  SensorModelParams p;
  p.beam_stride = 3;
  SensorModel m(p);
  m.set_map(room_map(boxes));
  std::mt19937 rng(9);
  ScanSimParams sp;
  sp.dropout = 0.0;
  const auto at = [](double) { return Pose2D{0.5, 1.0, 0.0}; };
  LaserScan scan = simulate_scan(boxes, at, 0.0, sp, rng);
  scan.ranges[0] = 0.0f;  // no return
  m.prepare_scan(scan, at(0), at(0));
  EXPECT_EQ(m.num_hit_beams() + m.num_no_return_beams(), 100);
  EXPECT_EQ(m.num_no_return_beams(), 1);
  // Off the map every beam scores like a random reading.
  const double off = m.log_likelihood({100.0, 100.0, 0.0});
  EXPECT_NEAR(off, 99 * m.log_p_at_distance(10.0) + std::log(p.z_max), 1e-2);
}

TEST(SensorModel, NearestCellLookupAlsoPrefersTheTruth) {
  const auto boxes = room();
  SensorModelParams p;
  p.bilinear = false;
  SensorModel m(p);
  m.set_map(room_map(boxes));
  std::mt19937 rng(10);
  const Pose2D truth{1.0, 2.0, -0.7};
  const auto at = [&](double) { return truth; };
  m.prepare_scan(simulate_scan(boxes, at, 0.0, {}, rng), truth, truth);
  const double best = m.log_likelihood(truth);
  EXPECT_LT(m.log_likelihood({truth.x + 0.1, truth.y, truth.theta}), best);
  EXPECT_LT(m.log_likelihood({truth.x, truth.y - 0.1, truth.theta}), best);
  EXPECT_LT(m.log_likelihood({truth.x, truth.y, truth.theta + 0.05}), best);
}
