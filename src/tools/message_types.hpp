#pragma once
// The project's message types by name and fingerprint, for tools that meet messages of unknown type
// (log_info, the log tests): which type a fingerprint belongs to, and whether a body decodes as a type.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace botlab {

struct ChannelNames;

struct MessageTypeInfo {
  std::string name;      // e.g. "lidar_t"
  int64_t fingerprint;   // Msg::getHash(): the first 8 bytes of every encoded message, big-endian
  // True when the bytes decode as this type and the decode consumes exactly len bytes.
  std::function<bool(const void* data, int len)> decodes;
};

// Every type in lcmtypes/ (pose_xyt_t and odometry_t share one fingerprint: same fields).
const std::vector<MessageTypeInfo>& message_types();
// The type with this name, or nullptr.
const MessageTypeInfo* message_type_by_name(const std::string& name);
// The names of the types with this fingerprint joined by "|" ("pose_xyt_t|odometry_t"), or "" if none.
std::string message_type_names(int64_t fingerprint);
// The type each named channel should carry (LIDAR -> lidar_t, TRUE_POSE -> pose_xyt_t, ...).
std::map<std::string, std::string> channel_types(const ChannelNames& names);
// The fingerprint an encoded message starts with (0 when len < 8).
int64_t message_fingerprint(const void* data, int len);

}  // namespace botlab
