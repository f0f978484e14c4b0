#pragma once
// Differential-drive robot body: a commanded (v, w) is followed within speed and acceleration limits,
// the pose is integrated exactly along the arc (Probabilistic Robotics eq. 5.9, the velocity motion
// model without noise: the true robot is noise-free; the sensors carry the noise), and a disc of the
// robot's radius is checked against the world's wall cells at every physics step. On a collision the
// robot stays at its last free pose with zero velocity and the step reports it; it never passes a wall
// (a physics step moves at most max_v * dt, a millimetre at the defaults, far less than a wall cell).
#include "common/pose.hpp"
#include "sim/world.hpp"

namespace botlab {

struct DriveParams {
  double max_v = 0.5;            // m/s, |forward speed| (an Mbot Classic tops out near 0.5-0.8 m/s)
  double max_w = 3.0;            // rad/s, |turn rate|
  double max_accel = 1.0;        // m/s^2
  double max_ang_accel = 8.0;    // rad/s^2
  double robot_radius = 0.1;     // m, the disc checked against walls
};

struct DriveStep {
  Pose2D before, after;   // pose at the start and end of the step
  double v = 0, w = 0;    // velocity actually applied during the step
  bool collided = false;  // the motion was blocked by a wall (after == before)
};

class DiffDrive {
 public:
  explicit DiffDrive(const DriveParams& params = {}, const Pose2D& start = {}) : p_(params), pose_(start) {}

  // The command to follow (clamped to the speed limits).
  void set_command(double v, double w);
  // Advances dt seconds: velocities ramp toward the command within the acceleration limits, then the
  // pose moves along the arc unless the disc at the new pose would overlap a wall.
  DriveStep step(double dt, const World& world);

  const Pose2D& pose() const { return pose_; }
  double v() const { return v_; }
  double w() const { return w_; }
  double cmd_v() const { return cmd_v_; }
  double cmd_w() const { return cmd_w_; }
  const DriveParams& params() const { return p_; }
  // Places the robot (used to start it somewhere); velocities are zeroed.
  void reset(const Pose2D& pose);

 private:
  DriveParams p_;
  Pose2D pose_;
  double v_ = 0, w_ = 0;
  double cmd_v_ = 0, cmd_w_ = 0;
};

// Exact integration of constant (v, w) over dt from `p` (straight line when w is ~0).
Pose2D integrate_arc(const Pose2D& p, double v, double w, double dt);

}  // namespace botlab
