#include "common/tum.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <new>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "common/text_input.hpp"

namespace botlab {
namespace {

constexpr double kMaxTumSeconds = 1e11;  // int64 microseconds hold it with room (3,000 years)

std::vector<TimedPose> read_tum_lines(const std::string& path) {
  LineReader f(path);
  std::vector<TimedPose> out;
  std::string line;
  while (f.next(&line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    double t, x, y, z, qx, qy, qz, qw;
    if (!(s >> t >> x >> y >> z >> qx >> qy >> qz >> qw))
      throw std::runtime_error(path + ":" + std::to_string(f.line_number()) + ": expected 8 numbers");
    if (!std::isfinite(t) || std::abs(t) > kMaxTumSeconds)
      throw std::runtime_error(path + ":" + std::to_string(f.line_number()) + ": timestamp is not a time");
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    out.push_back({static_cast<int64_t>(std::llround(t * 1e6)), {x, y, wrap_angle(yaw)}});
  }
  return out;
}

}  // namespace

void write_tum(const std::string& path, const std::vector<TimedPose>& poses) {
  std::string text;
  char line[1100];  // three doubles in %.6f (at most 317 characters each) and two in [-1, 1]
  for (const auto& p : poses) {
    const double h = 0.5 * p.pose.theta;
    const int n = std::snprintf(line, sizeof line, "%.6f %.6f %.6f 0 0 0 %.9f %.9f\n", p.utime * 1e-6, p.pose.x,
                                p.pose.y, std::sin(h), std::cos(h));
    if (n > 0) text.append(line, std::min(static_cast<size_t>(n), sizeof line - 1));
  }
  write_file_atomic(path, text);
}

std::vector<TimedPose> read_tum(const std::string& path) {
  try {
    return read_tum_lines(path);
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(path + ": out of memory reading the trajectory");
  }
}

}  // namespace botlab
