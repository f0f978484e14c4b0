#pragma once
// The motion controller's LCM adapter: CONTROLLER_PATH and a pose channel in, MBOT_MOTOR_COMMAND out at a
// fixed rate. The control law is MotionController (motion_controller.hpp).
#include <string>

#include "common/channels.hpp"
#include "mbot/motion_controller.hpp"

namespace botlab {

enum class ControllerClock {
  kSync,  // the poses' clock, estimated from arriving messages (ClockSync): robot, laptop or simulator
  kWall,  // this machine's wall clock (all processes on one machine, stamping wall-clock time)
};

struct MotionControllerRunOptions {
  std::string lcm_url;
  ChannelNames channels;
  std::string pose_channel;        // empty: channels.slam_pose
  ControllerParams params;
  double rate_hz = 25.0;           // command rate
  ControllerClock clock = ControllerClock::kSync;
  double duration_s = 0.0;         // > 0: exit after this long (wall clock)
  bool verbose = false;            // print the mode when it changes
  bool quiet = false;              // no start-up or final line on stderr
};

// Runs until SIGINT/SIGTERM (sending a stop command before exiting). Returns the exit code.
int run_motion_controller(const MotionControllerRunOptions& opt);

}  // namespace botlab
