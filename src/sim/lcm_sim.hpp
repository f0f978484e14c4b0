#pragma once
// The simulator's LCM adapter: turns MbotSim outputs into botlab messages, writes them to an LCM log
// (scripted mode) or publishes them live. The physics stays in MbotSim (mbot_sim.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "common/channels.hpp"
#include "sim/mbot_sim.hpp"
#include "sim/route.hpp"

namespace botlab {

// One encoded message ready for a log or a publish.
struct SimEvent {
  int64_t utime;
  const std::string* channel;
  std::vector<uint8_t> data;
};

struct EventOptions {
  bool slam_pose = true;  // SLAM_POSE = the true pose at each scan's end, utime = the scan's utime
};

// Encodes the outputs as events in time order (ties: lidar, slam pose, odometry, encoders, true pose,
// timesync). Channel pointers point into `channels`, which must outlive the events.
std::vector<SimEvent> encode_outputs(const SimOutputs& out, const ChannelNames& channels, const EventOptions& opt);

struct ScriptedOptions {
  std::string out_path;              // the LCM log to write
  ChannelNames channels;
  EventOptions events;
  double control_rate_hz = 50.0;     // the driver's command rate (also MBOT_MOTOR_COMMAND in the log)
  double tail_s = 1.0;               // keep logging this long, stopped, after the route ends
  double max_sim_s = 3600.0;         // give up after this much simulated time
  bool log_commands = true;          // write MBOT_MOTOR_COMMAND
};

struct ScriptedResult {
  bool ok = false;
  std::string message;               // why it failed (collision, no progress, ...)
  double sim_seconds = 0;
  int scans = 0;
  int collisions = 0;
  double distance_m = 0;
  TimedPose final_true, final_odometry;
  double max_odometry_error_m = 0;   // largest |odometry - true| position gap at an odometry sample
};

// Drives `route` headless in `world` as fast as possible and writes the log. A collision ends the
// run with ok = false and a message naming the route line; the log written so far is kept.
ScriptedResult run_scripted(const World& world, const Route& route, const SimParams& params,
                            const ScriptedOptions& opt);

struct LiveOptions {
  std::string lcm_url;               // resolved URL
  ChannelNames channels;
  EventOptions events{false};        // live: SLAM publishes SLAM_POSE, the simulator does not by default
  double speed = 1.0;                // simulated seconds per wall-clock second
  double tick_s = 0.01;              // wall-clock period of the loop
  double duration_s = 0.0;           // > 0: stop after this much simulated time
  bool verbose = true;
};

// Runs the simulator live on LCM until SIGINT/SIGTERM (or duration_s). Returns a process exit code.
int run_live(const World& world, const SimParams& params, const LiveOptions& opt);

}  // namespace botlab
