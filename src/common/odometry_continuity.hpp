#pragma once
// Odometry discontinuities: wheel odometry that jumps by metres between two consecutive messages (a
// firmware or driver restart that zeroes the pose, a reset by another process, a corrupt value) is not
// motion the robot made. Fed to the action model it would teleport every particle by the jump. The
// check sits where ODOMETRY enters: a step between two messages that is larger than the robot can move
// in the time between them is treated as a reset of the odometry frame. The step is replaced by no
// motion, and every later message is re-expressed in the frame the odometry had before the jump, so the
// stream handed on stays continuous and the filter keeps localizing on the scans.
#include <cstdint>
#include <optional>

#include "common/pose.hpp"

namespace botlab {

struct OdometryContinuityParams {
  bool enabled = true;
  // A step is plausible up to max_speed * dt + allowance (translation) and max_turn_rate * dt +
  // allowance (rotation). Wheel odometry at 50 Hz moves millimetres between messages (the Mbot tops out
  // near 0.8 m/s and 4 rad/s), but imported logs are rougher: the corrected Intel log with
  // carmen2lcm --odometry-noise 0.05,... steps up to 0.9 m and 0.7 rad between messages stamped 10-20 ms
  // apart. The allowances leave a margin over that, so only resets of metres (or of most of a turn)
  // trip the check; a 2 s odometry outage at full speed is still motion.
  double max_speed_mps = 2.0;
  double max_turn_rate_radps = 10.0;
  double translation_allowance_m = 1.5;
  double rotation_allowance_rad = 1.5;
  // Coordinates beyond this are no odometry (a random body that decodes, a corrupt value): refused like
  // NaN, since composing frames with them would lose every digit of the real motion.
  double max_abs_coordinate_m = 1e5;
};

class OdometryContinuity {
 public:
  explicit OdometryContinuity(OdometryContinuityParams params = {}) : params_(params) {}

  // The odometry pose in the continuous frame. Sets *jumped when this message's step from the previous
  // one was implausible (and was replaced by no motion). Messages not after the previous one in time
  // are passed through in the current frame and leave the state alone (the pose buffer rejects them).
  // Nothing for a pose with a NaN or infinite field, or coordinates beyond max_abs_coordinate_m: it is
  // unusable and is not remembered either.
  std::optional<TimedPose> correct(const TimedPose& raw, bool* jumped);
  // The stream restarted elsewhere in time (a rebooted robot, a replayed log; common/stream_clock.hpp):
  // the next message starts the new stream at the last continuous pose, whatever its stamp and pose.
  void restart();

  int64_t jumps() const { return jumps_; }
  // The step of the last jump, in the raw odometry (for the warning).
  double last_jump_m() const { return last_jump_m_; }
  double last_jump_rad() const { return last_jump_rad_; }

 private:
  OdometryContinuityParams params_;
  bool have_last_ = false;
  bool restarting_ = false;
  TimedPose last_raw_;
  Pose2D correction_;  // continuous = compose(correction_, raw)
  int64_t jumps_ = 0;
  double last_jump_m_ = 0.0, last_jump_rad_ = 0.0;
};

}  // namespace botlab
