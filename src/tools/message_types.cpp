#include "tools/message_types.hpp"

#include "common/channels.hpp"
#include "common/lcm_decode.hpp"

#include <lcmtypes/exploration_status_t.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/mbot_encoder_t.hpp>
#include <lcmtypes/mbot_imu_t.hpp>
#include <lcmtypes/mbot_motor_command_t.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/particle_t.hpp>
#include <lcmtypes/particles_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>
#include <lcmtypes/timestamp_t.hpp>

namespace botlab {
namespace {

template <class Msg>
MessageTypeInfo info() {
  // The checked decoder (common/lcm_decode.hpp): a corrupt array length is a mismatch, not an
  // allocation of gigabytes.
  return {Msg::getTypeName(), Msg::getHash(), [](const void* data, int len) {
            Msg m;
            return decode_message(data, len, &m) && m.getEncodedSize() == len;
          }};
}

}  // namespace

const std::vector<MessageTypeInfo>& message_types() {
  static const std::vector<MessageTypeInfo> types = {
      info<lidar_t>(),          info<pose_xyt_t>(),       info<odometry_t>(),
      info<occupancy_grid_t>(), info<particle_t>(),       info<particles_t>(),
      info<robot_path_t>(),     info<mbot_motor_command_t>(), info<mbot_encoder_t>(),
      info<mbot_imu_t>(),       info<timestamp_t>(),      info<exploration_status_t>()};
  return types;
}

const MessageTypeInfo* message_type_by_name(const std::string& name) {
  for (const auto& t : message_types())
    if (t.name == name) return &t;
  return nullptr;
}

std::string message_type_names(int64_t fingerprint) {
  std::string out;
  for (const auto& t : message_types()) {
    if (t.fingerprint != fingerprint) continue;
    if (!out.empty()) out += "|";
    out += t.name;
  }
  return out;
}

std::map<std::string, std::string> channel_types(const ChannelNames& n) {
  return {{n.lidar, "lidar_t"},
          {n.odometry, "odometry_t"},
          {n.true_pose, "pose_xyt_t"},
          {n.slam_pose, "pose_xyt_t"},
          {n.slam_map, "occupancy_grid_t"},
          {n.slam_particles, "particles_t"},
          {n.controller_path, "robot_path_t"},
          {n.exploration_status, "exploration_status_t"},
          {n.motor_command, "mbot_motor_command_t"},
          {n.encoders, "mbot_encoder_t"},
          {n.imu, "mbot_imu_t"},
          {n.timesync, "timestamp_t"},
          {n.goal, "pose_xyt_t"}};
}

int64_t message_fingerprint(const void* data, int len) {
  if (len < 8) return 0;
  const auto* b = static_cast<const uint8_t*>(data);
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | b[i];
  return static_cast<int64_t>(v);
}

}  // namespace botlab
