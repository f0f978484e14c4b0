#include "sim/mbot_sim.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace botlab {
namespace {

constexpr double kContactClearance = 0.01;  // m: a contact ends when the robot is this far from the wall

int64_t period_us(double rate_hz) {
  if (!(rate_hz > 0)) throw std::invalid_argument("simulator output rates must be positive");
  return std::max<int64_t>(1, std::llround(1e6 / rate_hz));
}

// The lidar's first beam comes one beam spacing after the start, so no beam falls on the start instant.
int64_t lidar_first_utime(const SimParams& p) {
  return p.start_utime + std::max<int64_t>(1, std::llround(1e6 / p.lidar.scan_rate_hz / p.lidar.beams_per_rev));
}

}  // namespace

ParamSchema sim_param_schema(SimParams* p) {
  ParamSchema s;
  s.add("drive.max_v", &p->drive.max_v, "forward speed limit, m/s", positive())
      .add("drive.max_w", &p->drive.max_w, "turn rate limit, rad/s", positive())
      .add("drive.max_accel", &p->drive.max_accel, "acceleration limit, m/s^2", positive())
      .add("drive.max_ang_accel", &p->drive.max_ang_accel, "angular acceleration limit, rad/s^2", positive())
      .add("drive.robot_radius_m", &p->drive.robot_radius, "the disc checked against walls, m", positive())
      .add("lidar.scan_rate_hz", &p->lidar.scan_rate_hz, "revolutions per second", between(0.5, 50.0))
      .add("lidar.beams_per_rev", &p->lidar.beams_per_rev, "beams per revolution", between(1, 10000))
      .add("lidar.max_range_m", &p->lidar.max_range, "farther walls give no return, m", positive())
      .add("lidar.min_range_m", &p->lidar.min_range, "shorter ranges are inside the robot: no return, m",
           non_negative())
      .add("lidar.range_sigma_m", &p->lidar.range_sigma, "range noise at 0 m, m", non_negative())
      .add("lidar.range_sigma_per_m", &p->lidar.range_sigma_per_m, "range noise growth per metre of range",
           non_negative())
      .add("lidar.dropout_probability", &p->lidar.dropout_probability, "chance that a beam returns nothing",
           between(0.0, 1.0))
      .add("lidar.theta_offset_rad", &p->lidar.theta_offset, "clockwise angle of beam 0, rad")
      .add("odometry.ticks_per_rev", &p->odometry.ticks_per_rev, "encoder ticks per wheel revolution", positive())
      .add("odometry.wheel_radius_m", &p->odometry.wheel_radius, "wheel radius the firmware assumes, m", positive())
      .add("odometry.wheelbase_m", &p->odometry.wheelbase, "wheelbase the firmware assumes, m", positive())
      .add("odometry.true_left_radius_m", &p->odometry.true_left_radius,
           "the real left wheel's radius (systematic error), m", positive())
      .add("odometry.true_right_radius_m", &p->odometry.true_right_radius,
           "the real right wheel's radius (systematic error), m", positive())
      .add("odometry.true_wheelbase_m", &p->odometry.true_wheelbase, "the real wheelbase (systematic error), m",
           positive())
      .add("odometry.slip_sigma", &p->odometry.slip_sigma, "random wheel slip: stationary std. dev. of the factor",
           between(0.0, 1.0))
      .add("odometry.slip_time_constant_s", &p->odometry.slip_time_constant_s, "correlation time of the slip, s",
           positive())
      .add("physics_step_us", &p->physics_step_us, "physics and collision step, us", between(1, 1e6))
      .add("odometry_rate_hz", &p->odometry_rate_hz, "ODOMETRY and MBOT_ENCODERS rate, Hz", positive())
      .add("true_pose_rate_hz", &p->true_pose_rate_hz, "TRUE_POSE rate, Hz", positive())
      .add("timesync_rate_hz", &p->timesync_rate_hz, "MBOT_TIMESYNC rate, Hz", positive());
  return s;
}

uint32_t derive_seed(uint32_t seed, uint32_t stream) {
  std::seed_seq seq{seed, stream, 0x5eed5u};
  uint32_t out;
  seq.generate(&out, &out + 1);
  return out;
}

MbotSim::MbotSim(World world, const SimParams& params)
    : world_(std::move(world)),
      p_(params),
      drive_(params.drive, params.start_pose),
      lidar_(params.lidar, lidar_first_utime(params), derive_seed(params.seed, 1)),
      encoders_(params.odometry, derive_seed(params.seed, 2)),
      odom_(params.odometry),
      utime_(params.start_utime),
      last_command_utime_(params.start_utime) {
  if (p_.physics_step_us <= 0) throw std::invalid_argument("physics_step_us must be positive");
  odom_period_us_ = period_us(p_.odometry_rate_hz);
  true_period_us_ = period_us(p_.true_pose_rate_hz);
  timesync_period_us_ = period_us(p_.timesync_rate_hz);
  next_odom_ = utime_ + odom_period_us_;
  next_true_ = utime_;
  next_timesync_ = utime_;
  emit_periodic();  // the true pose and a timesync at the start instant
}

void MbotSim::set_command(double v, double w) {
  drive_.set_command(v, w);
  last_command_utime_ = utime_;
}

void MbotSim::step(double dt_s) { step_us(static_cast<int64_t>(std::llround(dt_s * 1e6))); }

void MbotSim::step_to(int64_t utime) {
  if (utime > utime_) step_us(utime - utime_);
}

void MbotSim::step_us(int64_t dt_us) {
  const int64_t target = utime_ + std::max<int64_t>(0, dt_us);
  while (utime_ < target) physics_step(std::min(p_.physics_step_us, target - utime_));
}

void MbotSim::physics_step(int64_t dt_us) {
  if (p_.command_timeout_s > 0 && utime_ - last_command_utime_ > std::llround(p_.command_timeout_s * 1e6))
    drive_.set_command(0, 0);
  const double dt = dt_us * 1e-6;
  const TimedPose before{utime_, drive_.pose()};
  const DriveStep s = drive_.step(dt, world_);
  utime_ += dt_us;
  if (s.collided && !blocked_) {
    ++collision_count_;
    out_.collisions.push_back({utime_, s.after, drive_.cmd_v(), drive_.cmd_w()});
  }
  // One contact lasts until the robot has backed off from the wall (pushing on it, it alternates
  // blocked and creeping steps, which are the same collision).
  const Pose2D& at = drive_.pose();
  blocked_ = s.collided || (blocked_ && world_.disc_collides(at.x, at.y, p_.drive.robot_radius + kContactClearance));
  const double ds = s.v * dt;
  const double dth = angle_diff(s.after.theta, s.before.theta);
  distance_ += std::abs(ds);
  encoders_.move(ds, dth, dt);
  lidar_.advance(before, {utime_, drive_.pose()}, world_, &out_.scans);
  emit_periodic();
}

void MbotSim::emit_periodic() {
  if (utime_ >= next_true_) {
    out_.true_poses.push_back({utime_, drive_.pose()});
    while (next_true_ <= utime_) next_true_ += true_period_us_;
  }
  if (utime_ >= next_odom_) {
    const EncoderReading r = encoders_.read(utime_);
    out_.encoders.push_back(r);
    out_.odometry.push_back(odom_.update(r));
    while (next_odom_ <= utime_) next_odom_ += odom_period_us_;
  }
  if (utime_ >= next_timesync_) {
    out_.timesyncs.push_back(utime_);
    while (next_timesync_ <= utime_) next_timesync_ += timesync_period_us_;
  }
}

SimOutputs MbotSim::take_outputs() {
  SimOutputs o = std::move(out_);
  out_ = SimOutputs{};
  return o;
}

}  // namespace botlab
