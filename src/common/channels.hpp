#pragma once
// Channel names, defaulting to botlab's. Every process that reads or writes channels takes them as
// flags (older botlab logs call the lidar channel RPLIDAR_LASER).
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

// Adds --lidar-channel, --odometry-channel, ... (one per field) to a CLI11 app.
void add_channel_flags(CLI::App& app, ChannelNames& names);
// Adds --lcm-url to a CLI11 app (see lcm_url.hpp).
void add_lcm_url_flag(CLI::App& app, std::string& url);

}  // namespace botlab
