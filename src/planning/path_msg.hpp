#pragma once
// Paths <-> robot_path_t. A robot_path_t of length 1 means "no path" (botlab's convention): make_path
// (path_pruning.hpp) already returns the start alone in that case.
#include <cstdint>
#include <vector>

#include <lcmtypes/robot_path_t.hpp>

#include "common/pose.hpp"

namespace botlab {

robot_path_t path_to_msg(const std::vector<Pose2D>& path, int64_t utime);
std::vector<Pose2D> path_from_msg(const robot_path_t& msg);  // uses min(path_length, path.size()) poses

}  // namespace botlab
