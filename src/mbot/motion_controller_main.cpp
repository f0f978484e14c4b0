// motion_controller: follows the robot_path_t on CONTROLLER_PATH with the pose on SLAM_POSE (or any pose
// channel) and publishes MBOT_MOTOR_COMMAND at a fixed rate. See motion_controller.hpp for the control law.
#include <CLI/CLI.hpp>

#include <iostream>

#include "common/channels.hpp"
#include "common/config_file.hpp"
#include "common/lcm_url.hpp"
#include "mbot/lcm_motion_controller.hpp"

int main(int argc, char** argv) {
  using namespace botlab;
  CLI::App app{"motion_controller: path follower for the Mbot (pure pursuit with speed and acceleration limits)"};
  MotionControllerRunOptions opt;
  std::string url;
  add_lcm_url_flag(app, url);
  add_channel_flags(app, opt.channels);
  app.add_option("--pose-channel", opt.pose_channel,
                 "pose_xyt_t channel to follow the path with (default: the SLAM pose channel; TRUE_POSE in the "
                 "simulator drives on ground truth)");
  app.add_option("--rate-hz", opt.rate_hz, "motor command rate")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  std::string clock = "sync";
  app.add_option("--clock", clock,
                 "time base for pose ages: sync = the poses' own clock, estimated from arriving messages (works "
                 "across machines and with the simulator's time); wall = this machine's wall clock")
      ->capture_default_str()
      ->check(CLI::IsMember({"sync", "wall"}));
  app.add_option("--duration", opt.duration_s, "exit after this many seconds (0 = run until SIGINT/SIGTERM)")
      ->capture_default_str();
  app.add_flag("--verbose,-v", opt.verbose, "print mode changes");
  app.add_flag("-q,--quiet", opt.quiet, "no start-up or final line on stderr");
  ControllerParams& p = opt.params;
  ParamSchema schema = controller_param_schema(&p);  // the control law's knobs: --config FILE (YAML)
  ConfigFlags config;
  config.add_to(app);
  double pose_offset = -1.0;
  app.add_option("--pose-time-offset", pose_offset,
                 "a pose holds for its utime plus this (s); default: 0.2 on the SLAM pose channel (SLAM_POSE "
                 "carries its scan's start time but estimates the scan's end), 0 on any other --pose-channel");
  CLI11_PARSE(app, argc, argv);
  if (const auto status = config.exit_status(schema, "motion_controller")) return *status;
  const bool slam = opt.pose_channel.empty() || opt.pose_channel == opt.channels.slam_pose;
  p.pose_time_offset_s = pose_offset >= 0.0 ? pose_offset : (slam ? 0.2 : 0.0);
  opt.lcm_url = resolve_lcm_url(url);
  opt.clock = clock == "wall" ? ControllerClock::kWall : ControllerClock::kSync;
  return run_motion_controller(opt);
}
