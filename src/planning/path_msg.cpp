#include "planning/path_msg.hpp"

#include <algorithm>

namespace botlab {

robot_path_t path_to_msg(const std::vector<Pose2D>& path, int64_t utime) {
  robot_path_t msg;
  msg.utime = utime;
  msg.path_length = static_cast<int32_t>(path.size());
  msg.path.resize(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    msg.path[i].utime = utime;
    msg.path[i].x = static_cast<float>(path[i].x);
    msg.path[i].y = static_cast<float>(path[i].y);
    msg.path[i].theta = static_cast<float>(path[i].theta);
  }
  return msg;
}

std::vector<Pose2D> path_from_msg(const robot_path_t& msg) {
  const std::size_t n = std::min<std::size_t>(std::max(msg.path_length, 0), msg.path.size());
  std::vector<Pose2D> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = {msg.path[i].x, msg.path[i].y, wrap_angle(msg.path[i].theta)};
  return out;
}

}  // namespace botlab
