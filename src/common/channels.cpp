#include "common/channels.hpp"

#include <CLI/CLI.hpp>

namespace botlab {

namespace {

struct ChannelFlag {
  Channel channel;
  const char* flag;
  std::string ChannelNames::*name;
  const char* doc;
};

// Every channel flag, in --help order: the one place their names and docs are written.
constexpr ChannelFlag kChannelFlags[] = {
    {Channel::kLidar, "--lidar-channel", &ChannelNames::lidar, "lidar_t scans"},
    {Channel::kOdometry, "--odometry-channel", &ChannelNames::odometry, "odometry_t"},
    {Channel::kTruePose, "--true-pose-channel", &ChannelNames::true_pose, "ground truth pose_xyt_t"},
    {Channel::kSlamPose, "--slam-pose-channel", &ChannelNames::slam_pose, "SLAM pose_xyt_t"},
    {Channel::kSlamMap, "--map-channel", &ChannelNames::slam_map, "occupancy_grid_t"},
    {Channel::kSlamParticles, "--particles-channel", &ChannelNames::slam_particles, "particles_t"},
    {Channel::kControllerPath, "--path-channel", &ChannelNames::controller_path, "robot_path_t"},
    {Channel::kExplorationStatus, "--exploration-channel", &ChannelNames::exploration_status, "exploration_status_t"},
    {Channel::kMotorCommand, "--motor-channel", &ChannelNames::motor_command, "mbot_motor_command_t"},
    {Channel::kEncoders, "--encoder-channel", &ChannelNames::encoders, "mbot_encoder_t"},
    {Channel::kImu, "--imu-channel", &ChannelNames::imu, "mbot_imu_t"},
    {Channel::kTimesync, "--timesync-channel", &ChannelNames::timesync, "timestamp_t"},
    {Channel::kGoal, "--goal-channel", &ChannelNames::goal, "pose_xyt_t goals for the motion planner"},
};

void add_flag(CLI::App& app, ChannelNames& n, const ChannelFlag& f) {
  app.add_option(f.flag, n.*f.name, f.doc)->capture_default_str()->group("Channels");
}

}  // namespace

void add_channel_flags(CLI::App& app, ChannelNames& n) {
  for (const ChannelFlag& f : kChannelFlags) add_flag(app, n, f);
}

void add_channel_flags(CLI::App& app, ChannelNames& n, std::initializer_list<Channel> used) {
  for (const ChannelFlag& f : kChannelFlags)
    for (Channel c : used)
      if (c == f.channel) add_flag(app, n, f);
}

void add_lcm_url_flag(CLI::App& app, std::string& url) {
  app.add_option("--lcm-url", url,
                 "LCM URL (default: $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)");
}

}  // namespace botlab
