#pragma once
// Trajectories as TUM text: "timestamp x y z qx qy qz qw" (seconds), readable by evo_ape / evo_rpe.
#include <string>
#include <vector>

#include "common/pose.hpp"

namespace botlab {

// Writes poses (z = 0, rotation about z), atomically (common/atomic_file.hpp). Throws std::runtime_error
// naming the file on failure.
void write_tum(const std::string& path, const std::vector<TimedPose>& poses);
// Reads a TUM file, bounded (common/text_input.hpp). Throws std::runtime_error naming the file and line of
// the first bad line (or of the first byte that is not text).
std::vector<TimedPose> read_tum(const std::string& path);

}  // namespace botlab
