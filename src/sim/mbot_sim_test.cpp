#include "sim/mbot_sim.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/world_file.hpp"

using namespace botlab;

namespace {

World room() { return parse_world_file("loop -2 -2 2 -2 2 2 -2 2\nbox 1 1 0.4 0.4\n", "room"); }

SimOutputs run(uint32_t seed, double seconds) {
  SimParams p;
  p.seed = seed;
  MbotSim sim(room(), p);
  SimOutputs all;
  for (int i = 0; i < static_cast<int>(seconds / 0.05); ++i) {
    sim.set_command(0.2, 0.5 * std::sin(i * 0.05));
    sim.step(0.05);
    SimOutputs o = sim.take_outputs();
    for (auto& s : o.scans) all.scans.push_back(std::move(s));
    all.odometry.insert(all.odometry.end(), o.odometry.begin(), o.odometry.end());
    all.true_poses.insert(all.true_poses.end(), o.true_poses.begin(), o.true_poses.end());
    all.encoders.insert(all.encoders.end(), o.encoders.begin(), o.encoders.end());
    all.timesyncs.insert(all.timesyncs.end(), o.timesyncs.begin(), o.timesyncs.end());
  }
  return all;
}

}  // namespace

TEST(MbotSim, OutputRatesAndTimes) {
  SimParams p;
  MbotSim sim(room(), p);
  EXPECT_EQ(sim.utime(), p.start_utime);
  sim.step(1.0);
  const SimOutputs o = sim.take_outputs();
  EXPECT_EQ(sim.utime(), p.start_utime + 1'000'000);
  EXPECT_EQ(o.scans.size(), 5u);  // the 5th revolution ends 133 us before 1 s
  EXPECT_EQ(o.odometry.size(), 50u);
  EXPECT_EQ(o.encoders.size(), 50u);
  EXPECT_EQ(o.true_poses.size(), 101u);  // including the start instant
  EXPECT_EQ(o.timesyncs.size(), 3u);
  EXPECT_EQ(o.odometry.back().utime, sim.utime());
  for (const SimScan& s : o.scans) {
    EXPECT_EQ(s.scan.size(), 300u);
    EXPECT_EQ(s.scan.utime, s.scan.times.back());
    EXPECT_GT(s.scan.utime, p.start_utime);
  }
  EXPECT_TRUE(sim.take_outputs().scans.empty());  // taken once
}

TEST(MbotSim, SameSeedSameOutputsOtherSeedOtherNoise) {
  const SimOutputs a = run(5, 6.0), b = run(5, 6.0), c = run(6, 6.0);
  ASSERT_EQ(a.scans.size(), b.scans.size());
  ASSERT_GT(a.scans.size(), 20u);
  for (std::size_t i = 0; i < a.scans.size(); ++i) EXPECT_EQ(a.scans[i].scan.ranges, b.scans[i].scan.ranges);
  ASSERT_EQ(a.odometry.size(), b.odometry.size());
  for (std::size_t i = 0; i < a.odometry.size(); ++i) {
    EXPECT_EQ(a.odometry[i].pose.x, b.odometry[i].pose.x);
    EXPECT_EQ(a.odometry[i].pose.theta, b.odometry[i].pose.theta);
  }
  // The truth does not depend on the seed; the sensors do.
  EXPECT_EQ(a.true_poses.back().pose.x, c.true_poses.back().pose.x);
  EXPECT_NE(a.scans[3].scan.ranges, c.scans[3].scan.ranges);
  EXPECT_NE(a.odometry.back().pose.x, c.odometry.back().pose.x);
}

TEST(MbotSim, CollisionIsReportedOnceAndTheRobotStays) {
  SimParams p;
  MbotSim sim(room(), p);
  sim.set_command(0.5, 0.0);  // the wall at x = 2 covers the cells from x = 1.95
  sim.step(8.0);
  const SimOutputs o = sim.take_outputs();
  ASSERT_EQ(o.collisions.size(), 1u);
  EXPECT_EQ(sim.collision_count(), 1);
  EXPECT_TRUE(sim.in_contact());
  EXPECT_NEAR(sim.true_pose().x, 1.85, 0.002);
  EXPECT_LE(sim.true_pose().x, 1.85);
  EXPECT_NEAR(o.collisions[0].pose.x, sim.true_pose().x, 0.002);  // it creeps while pushing
  EXPECT_NEAR(sim.distance_driven(), sim.true_pose().x, 1e-9);
}

TEST(MbotSim, CommandTimeoutStopsTheRobot) {
  SimParams p;
  p.command_timeout_s = 0.5;
  MbotSim sim(room(), p);
  sim.set_command(0.2, 0.0);
  sim.step(2.0);
  EXPECT_EQ(sim.velocity(), 0.0);
  EXPECT_LT(sim.true_pose().x, 0.2);
}
