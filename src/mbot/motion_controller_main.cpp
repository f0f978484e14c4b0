// motion_controller: follows the robot_path_t on CONTROLLER_PATH with the pose on SLAM_POSE (or any pose
// channel) and publishes MBOT_MOTOR_COMMAND at a fixed rate. See motion_controller.hpp for the control law.
#include <CLI/CLI.hpp>

#include "common/channels.hpp"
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
  app.add_option("--duration", opt.duration_s, "exit after this many seconds (0 = run until SIGINT/SIGTERM)");
  app.add_flag("--verbose,-v", opt.verbose, "print mode changes");
  ControllerParams& p = opt.params;
  const auto g = "Control law";
  app.add_option("--max-v", p.max_v, "m/s")->capture_default_str()->group(g)->check(CLI::PositiveNumber);
  app.add_option("--max-w", p.max_w, "rad/s")->capture_default_str()->group(g)->check(CLI::PositiveNumber);
  app.add_option("--max-accel", p.max_accel, "m/s^2")->capture_default_str()->group(g)->check(CLI::PositiveNumber);
  app.add_option("--max-decel", p.max_decel, "m/s^2")->capture_default_str()->group(g)->check(CLI::PositiveNumber);
  app.add_option("--max-ang-accel", p.max_ang_accel, "rad/s^2")->capture_default_str()->group(g)->check(CLI::PositiveNumber);
  app.add_option("--lookahead", p.lookahead_min_m, "minimum lookahead, m")->capture_default_str()->group(g)->check(CLI::PositiveNumber);
  app.add_option("--goal-tolerance", p.goal_tolerance_m, "m")->capture_default_str()->group(g)->check(CLI::PositiveNumber);
  app.add_option("--heading-tolerance", p.final_heading_tolerance_rad,
                 "turn to the last pose's heading within this (rad); <= 0: ignore the heading")->capture_default_str()->group(g);
  app.add_option("--turn-in-place", p.turn_in_place_rad, "heading error (rad) above which the robot turns in place")
      ->capture_default_str()->group(g)->check(CLI::PositiveNumber);
  app.add_option("--pose-timeout", p.pose_timeout_s, "stop when the pose is older than this (s, by its utime)")
      ->capture_default_str()->group(g)->check(CLI::PositiveNumber);
  app.add_option("--max-prediction", p.max_prediction_s, "carry the pose forward along the sent commands up to this (s)")
      ->capture_default_str()->group(g)->check(CLI::NonNegativeNumber);
  double pose_offset = -1.0;
  app.add_option("--pose-time-offset", pose_offset,
                 "a pose holds for its utime plus this (s); default: 0.2 on the SLAM pose channel (SLAM_POSE "
                 "carries its scan's start time but estimates the scan's end), 0 on any other --pose-channel")
      ->group(g);
  CLI11_PARSE(app, argc, argv);
  const bool slam = opt.pose_channel.empty() || opt.pose_channel == opt.channels.slam_pose;
  p.pose_time_offset_s = pose_offset >= 0.0 ? pose_offset : (slam ? 0.2 : 0.0);
  opt.lcm_url = resolve_lcm_url(url);
  opt.clock = clock == "wall" ? ControllerClock::kWall : ControllerClock::kSync;
  return run_motion_controller(opt);
}
