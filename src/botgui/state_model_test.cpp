#include <gtest/gtest.h>

#include <cmath>

#include "botgui/state_model.hpp"
#include "slam/occupancy_grid_msg.hpp"

using namespace botlab;
using namespace botlab::gui;

namespace {
occupancy_grid_t small_map_msg() {
  OccupancyGrid g(GridGeometry{-1.0, -1.0, 0.1, 20, 20}, -50);
  for (int x = 0; x < 20; ++x) g(x, 19) = 100;
  return grid_to_msg(g, 1234);
}
pose_xyt_t pose_msg(int64_t t, double x, double y, double th) {
  pose_xyt_t m;
  m.utime = t;
  m.x = static_cast<float>(x);
  m.y = static_cast<float>(y);
  m.theta = static_cast<float>(th);
  return m;
}
}  // namespace

TEST(StateModel, TakesAMapAndRejectsAnInconsistentOne) {
  StateModel m;
  m.on_map(small_map_msg());
  ASSERT_TRUE(m.state().map);
  EXPECT_EQ(m.state().map_version, 1u);
  EXPECT_EQ((*m.state().map)(3, 19), 100);
  occupancy_grid_t bad = small_map_msg();
  bad.num_cells = 7;
  bad.cells.resize(7);
  m.on_map(bad);
  EXPECT_EQ(m.state().map_version, 1u);  // kept the good one
  EXPECT_NE(m.state().last_error.find("map"), std::string::npos);
}

TEST(StateModel, CallsTheFrontierHookOnEveryMap) {
  StateModel m;
  int calls = 0;
  m.set_frontier_finder([&](const OccupancyGrid& g) {
    ++calls;
    return std::vector<CellIndex>{{1, 2}, {g.width() - 1, 0}};
  });
  m.on_map(small_map_msg());
  m.on_map(small_map_msg());
  EXPECT_EQ(calls, 2);
  ASSERT_EQ(m.state().frontier_cells.size(), 2u);
  EXPECT_EQ(m.state().frontier_cells[1], (CellIndex{19, 0}));
}

TEST(StateModel, TracesAreDecimatedAndCleared) {
  StateModel m;  // keeps a point per 1 cm of motion
  for (int i = 0; i < 1000; ++i) m.on_pose(PoseSource::kTrue, pose_msg(1000 + i, i * 0.001, 0.0, 0.0));
  const PoseTrack& t = m.state().poses[0];
  EXPECT_EQ(t.count, 1000);
  EXPECT_GE(t.trace.size(), 90u);
  EXPECT_LE(t.trace.size(), 101u);
  EXPECT_NEAR(t.latest->pose.x, 0.999, 1e-6);
  m.clear_traces();
  EXPECT_TRUE(m.state().poses[0].trace.empty());
  EXPECT_TRUE(m.state().poses[0].latest);  // the latest pose stays
}

TEST(StateModel, AlignsOdometryToTheFirstTruePose) {
  StateModel m;
  m.on_pose(PoseSource::kTrue, pose_msg(10, 1.0, 2.0, M_PI / 2));
  odometry_t o{};
  o.utime = 11;
  m.on_odometry(o);  // odometry starts at (0, 0, 0)
  o.utime = 20;
  o.x = 1.0f;  // moved 1 m forward in its own frame
  m.on_odometry(o);
  const auto raw = display_pose(m.state(), PoseSource::kOdometry, false);
  const auto aligned = display_pose(m.state(), PoseSource::kOdometry, true);
  ASSERT_TRUE(raw && aligned);
  EXPECT_NEAR(raw->x, 1.0, 1e-6);
  EXPECT_NEAR(aligned->x, 1.0, 1e-6);   // forward is +y in the true frame
  EXPECT_NEAR(aligned->y, 3.0, 1e-6);
  EXPECT_NEAR(aligned->theta, M_PI / 2, 1e-6);
}

TEST(StateModel, PlacesTheScanClockwiseFromThePoseAtItsTime) {
  StateModel m;
  lidar_t scan;
  scan.utime = 1'000'000;
  scan.num_ranges = 2;
  scan.ranges = {1.0f, 2.0f};
  scan.thetas = {0.0f, static_cast<float>(M_PI / 2)};
  scan.times = {1'000'000, 1'100'000};
  scan.intensities = {0, 0};
  m.on_scan(scan);
  std::vector<WorldRay> rays;
  PoseSource used;
  EXPECT_FALSE(place_latest_scan(m.state(), false, &rays, &used));  // no pose yet
  m.on_pose(PoseSource::kTrue, pose_msg(900'000, 5.0, 5.0, 0.0));
  m.on_pose(PoseSource::kTrue, pose_msg(1'200'000, 5.0, 5.0, 0.0));
  m.on_pose(PoseSource::kSlam, pose_msg(900'000, 1.0, 1.0, 0.0));
  m.on_pose(PoseSource::kSlam, pose_msg(1'200'000, 1.0, 1.0, 0.0));
  ASSERT_TRUE(place_latest_scan(m.state(), false, &rays, &used));
  EXPECT_EQ(used, PoseSource::kSlam);  // SLAM_POSE is preferred
  ASSERT_EQ(rays.size(), 2u);
  EXPECT_NEAR(rays[0].x0, 1.0, 1e-6);
  EXPECT_NEAR(rays[0].dx, 1.0, 1e-6);   // theta 0: straight ahead
  EXPECT_NEAR(rays[1].dy, -1.0, 1e-6);  // theta +pi/2 clockwise: to the right (-y)
  EXPECT_FLOAT_EQ(rays[1].range, 2.0f);
}

TEST(StateModel, PathOfLengthOneMeansNotFound) {
  StateModel m;
  robot_path_t p;
  p.utime = 1;
  p.path_length = 1;
  p.path = {pose_msg(1, 0, 0, 0)};
  m.on_path(p);
  EXPECT_TRUE(m.state().path_not_found);
  EXPECT_TRUE(m.state().path.empty());
  p.path_length = 3;
  p.path = {pose_msg(1, 0, 0, 0), pose_msg(1, 1, 0, 0), pose_msg(1, 1, 1, 0)};
  m.on_path(p);
  EXPECT_FALSE(m.state().path_not_found);
  EXPECT_EQ(m.state().path.size(), 3u);
}

TEST(StateModel, StatusParticlesAndEventTimes) {
  StateModel m;
  exploration_status_t s{};
  s.state = exploration_status_t::STATE_RETURNING_HOME;
  s.status = exploration_status_t::STATUS_IN_PROGRESS;
  s.has_target = true;
  s.target_x = 1.5f;
  s.target_y = -0.5f;
  m.on_status(s);
  EXPECT_TRUE(m.state().exploration.has_target);
  EXPECT_STREQ(exploration_state_name(m.state().exploration.state), "Returning home");
  particles_t ps;
  ps.utime = 5;
  ps.num_particles = 2;
  ps.particles.resize(2);
  ps.particles[1].pose = pose_msg(5, 0.5, 0.25, 4.0);
  m.on_particles(ps);
  ASSERT_EQ(m.state().particles.size(), 2u);
  EXPECT_NEAR(m.state().particles[1].pose.theta, 4.0 - 2 * M_PI, 1e-6);  // wrapped
  m.note_event_time(100);
  m.note_event_time(350);
  EXPECT_EQ(m.state().first_event_utime, 100);
  EXPECT_EQ(m.state().last_event_utime, 350);
}

TEST(StateModel, RejectsANonFinitePose) {
  StateModel m;
  m.on_pose(PoseSource::kSlam, pose_msg(1, NAN, 0, 0));
  EXPECT_FALSE(m.state().poses[2].latest);
  EXPECT_FALSE(m.state().last_error.empty());
}

TEST(StateModel, ComputesFrontierCellsOfEveryMapByDefault) {
  // Free on the left half inside walls along the grid's edges, unknown on the right: the frontier is the
  // free column next to the unknown (free cells on the grid's edge would be frontier cells too).
  OccupancyGrid g(GridGeometry{0.0, 0.0, 0.05, 20, 10}, 0);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) g(x, y) = (x == 0 || y == 0 || y == 9) ? 100 : -60;
  }
  StateModel m;
  m.on_map(grid_to_msg(g, 1));
  ASSERT_EQ(m.state().frontier_cells.size(), 8u);
  for (const CellIndex& c : m.state().frontier_cells) EXPECT_EQ(c.x, 9);
  StateModelParams off;
  off.compute_frontiers = false;
  StateModel none(off);
  none.on_map(grid_to_msg(g, 1));
  EXPECT_TRUE(none.state().frontier_cells.empty());
}
