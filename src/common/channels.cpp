#include "common/channels.hpp"

#include <CLI/CLI.hpp>

namespace botlab {

void add_channel_flags(CLI::App& app, ChannelNames& n) {
  const auto g = "Channels";
  app.add_option("--lidar-channel", n.lidar, "lidar_t scans")->capture_default_str()->group(g);
  app.add_option("--odometry-channel", n.odometry, "odometry_t")->capture_default_str()->group(g);
  app.add_option("--true-pose-channel", n.true_pose, "ground truth pose_xyt_t")->capture_default_str()->group(g);
  app.add_option("--slam-pose-channel", n.slam_pose, "SLAM pose_xyt_t")->capture_default_str()->group(g);
  app.add_option("--map-channel", n.slam_map, "occupancy_grid_t")->capture_default_str()->group(g);
  app.add_option("--particles-channel", n.slam_particles, "particles_t")->capture_default_str()->group(g);
  app.add_option("--path-channel", n.controller_path, "robot_path_t")->capture_default_str()->group(g);
  app.add_option("--exploration-channel", n.exploration_status, "exploration_status_t")->capture_default_str()->group(g);
  app.add_option("--motor-channel", n.motor_command, "mbot_motor_command_t")->capture_default_str()->group(g);
  app.add_option("--encoder-channel", n.encoders, "mbot_encoder_t")->capture_default_str()->group(g);
  app.add_option("--imu-channel", n.imu, "mbot_imu_t")->capture_default_str()->group(g);
  app.add_option("--timesync-channel", n.timesync, "timestamp_t")->capture_default_str()->group(g);
  app.add_option("--goal-channel", n.goal, "pose_xyt_t goals for the motion planner")->capture_default_str()->group(g);
}

void add_lcm_url_flag(CLI::App& app, std::string& url) {
  app.add_option("--lcm-url", url,
                 "LCM URL (default: $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)");
}

}  // namespace botlab
