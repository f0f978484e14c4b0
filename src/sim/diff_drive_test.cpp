#include "sim/diff_drive.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/world_file.hpp"

using namespace botlab;

namespace {
World open_world() { return parse_world_file("grid -5 -5 10 10\nwall 4.9 -4.9 4.9 -4.8\n", "t"); }
}  // namespace

TEST(DiffDrive, SpeedAndAccelerationLimits) {
  const World w = open_world();
  DriveParams p;
  DiffDrive d(p);
  d.set_command(2.0, -9.0);  // beyond the limits: clamped
  EXPECT_DOUBLE_EQ(d.cmd_v(), p.max_v);
  EXPECT_DOUBLE_EQ(d.cmd_w(), -p.max_w);
  d.step(0.1, w);
  EXPECT_NEAR(d.v(), p.max_accel * 0.1, 1e-12);
  EXPECT_NEAR(d.w(), -p.max_ang_accel * 0.1, 1e-12);
  for (int i = 0; i < 100; ++i) d.step(0.01, w);
  EXPECT_DOUBLE_EQ(d.v(), p.max_v);
  EXPECT_DOUBLE_EQ(d.w(), -p.max_w);
  d.set_command(NAN, 1.0);  // a bad command stops the forward motion
  EXPECT_EQ(d.cmd_v(), 0.0);
}

TEST(DiffDrive, ArcIntegrationIsExact) {
  // Half a circle of radius 0.5 m at v = 0.5, w = 1: from (0,0,0) to (0, 1, pi), in any number of steps.
  Pose2D p;
  for (int i = 0; i < 7; ++i) p = integrate_arc(p, 0.5, 1.0, M_PI / 7);
  EXPECT_NEAR(p.x, 0.0, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(p.theta), M_PI, 1e-12);
  const Pose2D s = integrate_arc({1, 2, M_PI / 2}, 0.3, 0.0, 2.0);
  EXPECT_NEAR(s.x, 1.0, 1e-12);
  EXPECT_NEAR(s.y, 2.6, 1e-12);
}

TEST(DiffDrive, CollisionStopsTheRobotBeforeTheWall) {
  // A wall across x = 1.0 .. 1.05; the robot drives at it from the origin.
  const World w = parse_world_file("grid -2 -2 4 4\nwall 1.025 -1.5 1.025 1.5\n", "t");
  DiffDrive d;
  d.set_command(0.5, 0.0);
  int collisions = 0;
  for (int i = 0; i < 2000; ++i) {
    const DriveStep s = d.step(0.002, w);
    collisions += s.collided;
    ASSERT_FALSE(w.disc_collides(d.pose().x, d.pose().y, 0.1));
    if (s.collided) {
      EXPECT_EQ(s.after.x, s.before.x);
      EXPECT_EQ(d.v(), 0.0);
    }
  }
  EXPECT_GT(collisions, 0);
  EXPECT_GT(d.pose().x, 0.89);   // it got to the wall...
  EXPECT_LE(d.pose().x, 0.9);    // ...and stopped with its disc outside it
  // Turning in place against the wall is allowed, and it can back away.
  d.set_command(-0.2, 1.0);
  for (int i = 0; i < 500; ++i) d.step(0.002, w);
  EXPECT_LT(d.pose().x, 0.85);
}
