#pragma once
// The Mbot simulator core: a plain library on simulated time, no LCM, no clock, no files.
//
//   World world = load_world("data/worlds/convex.world");
//   SimParams p;  p.seed = 7;
//   MbotSim sim(world, p);
//   sim.set_command(0.3, 0.0);      // m/s, rad/s (held until the next call)
//   sim.step(0.05);                  // advance 50 ms of simulated time
//   SimOutputs out = sim.take_outputs();   // everything produced since the last take_outputs()
//
// Outputs, each in time order: completed lidar scans (LaserScan, utime = end of the scan, with the
// true poses at its first and last beams), odometry poses (odometry frame, starts at 0,0,0), true
// poses (world frame), encoder readings, MBOT_TIMESYNC times and collisions. Time starts at
// params.start_utime and advances in physics steps of params.physics_step_us. Deterministic: the same
// world, parameters (seed) and sequence of set_command/step calls give identical outputs.
#include <cstdint>
#include <vector>

#include "common/param_schema.hpp"
#include "common/pose.hpp"
#include "sim/diff_drive.hpp"
#include "sim/lidar.hpp"
#include "sim/odometry.hpp"
#include "sim/world.hpp"

namespace botlab {

struct SimParams {
  DriveParams drive;
  LidarParams lidar;
  OdometryParams odometry;
  uint32_t seed = 1;                              // seeds every random stream (lidar, slip)
  int64_t start_utime = 1'700'000'000'000'000;    // fixed epoch (2023-11-14), not the wall clock
  Pose2D start_pose;                              // true start pose in the world (odometry starts at 0,0,0)
  int64_t physics_step_us = 2000;                 // physics / collision step
  double odometry_rate_hz = 50.0;                 // ODOMETRY and MBOT_ENCODERS
  double true_pose_rate_hz = 100.0;               // TRUE_POSE
  double timesync_rate_hz = 2.0;                  // MBOT_TIMESYNC
  double command_timeout_s = 0.0;                 // > 0: stop when no command came for this long (firmware watchdog)
};

// The simulated robot's physics, lidar, odometry and rates by name ("lidar.beams_per_rev", ...), with their
// docs and valid ranges. Seed, start pose and start time are per run: not in the schema.
ParamSchema sim_param_schema(SimParams* p);

struct SimCollision {
  int64_t utime = 0;
  Pose2D pose;  // where the robot stopped
  double cmd_v = 0, cmd_w = 0;
};

struct SimOutputs {
  std::vector<SimScan> scans;
  std::vector<TimedPose> odometry;
  std::vector<TimedPose> true_poses;
  std::vector<EncoderReading> encoders;
  std::vector<int64_t> timesyncs;
  std::vector<SimCollision> collisions;  // one per contact: a blocked step after a free one
};

class MbotSim {
 public:
  MbotSim(World world, const SimParams& params);

  void set_command(double v, double w);
  // Advances dt seconds (rounded to whole microseconds) of simulated time.
  void step(double dt_s);
  void step_us(int64_t dt_us);
  // Advances to an absolute simulated time (no-op if it is not in the future).
  void step_to(int64_t utime);
  // Everything produced since the previous call (moves it out; the simulator keeps nothing).
  SimOutputs take_outputs();

  int64_t utime() const { return utime_; }
  const Pose2D& true_pose() const { return drive_.pose(); }
  const Pose2D& odometry_pose() const { return odom_.pose(); }
  double velocity() const { return drive_.v(); }
  double turn_rate() const { return drive_.w(); }
  int collision_count() const { return collision_count_; }
  bool in_contact() const { return blocked_; }
  double distance_driven() const { return distance_; }
  const World& world() const { return world_; }
  const SimParams& params() const { return p_; }

 private:
  void physics_step(int64_t dt_us);
  void emit_periodic();

  World world_;
  SimParams p_;
  DiffDrive drive_;
  SpinningLidar lidar_;
  WheelEncoders encoders_;
  OdometryIntegrator odom_;
  int64_t utime_;
  int64_t last_command_utime_;
  int64_t odom_period_us_, true_period_us_, timesync_period_us_;
  int64_t next_odom_, next_true_, next_timesync_;
  bool blocked_ = false;
  int collision_count_ = 0;
  double distance_ = 0;
  SimOutputs out_;
};

// Derives independent seeds for the simulator's random streams from one seed.
uint32_t derive_seed(uint32_t seed, uint32_t stream);

}  // namespace botlab
