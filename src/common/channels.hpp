#pragma once
// Channel names, defaulting to botlab's. Every process that reads or writes channels takes them as
// flags (older botlab logs call the lidar channel RPLIDAR_LASER).
#include <initializer_list>
#include <string>

namespace CLI { class App; }

namespace botlab {

struct ChannelNames {
  std::string lidar = "LIDAR";
  std::string odometry = "ODOMETRY";
  std::string true_pose = "TRUE_POSE";
  std::string slam_pose = "SLAM_POSE";
  std::string slam_map = "SLAM_MAP";
  std::string slam_particles = "SLAM_PARTICLES";
  std::string controller_path = "CONTROLLER_PATH";
  std::string exploration_status = "EXPLORATION_STATUS";
  std::string motor_command = "MBOT_MOTOR_COMMAND";
  std::string encoders = "MBOT_ENCODERS";
  std::string imu = "MBOT_IMU";
  std::string timesync = "MBOT_TIMESYNC";
  std::string goal = "MOTION_PLANNER_GOAL";   // goals for the motion planner (viewer click, command line)
};

// One per field of ChannelNames, to name the channels a program uses.
enum class Channel {
  kLidar, kOdometry, kTruePose, kSlamPose, kSlamMap, kSlamParticles, kControllerPath, kExplorationStatus,
  kMotorCommand, kEncoders, kImu, kTimesync, kGoal
};

// Adds --lidar-channel, --odometry-channel, ... (one per field) to a CLI11 app.
void add_channel_flags(CLI::App& app, ChannelNames& names);
// The same for the channels a program uses only, so its --help lists no flag it would ignore.
void add_channel_flags(CLI::App& app, ChannelNames& names, std::initializer_list<Channel> used);
// Adds --lcm-url to a CLI11 app (see lcm_url.hpp).
void add_lcm_url_flag(CLI::App& app, std::string& url);

}  // namespace botlab
