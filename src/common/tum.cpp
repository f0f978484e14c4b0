#include "common/tum.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace botlab {

void write_tum(const std::string& path, const std::vector<TimedPose>& poses) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write trajectory");
  f << std::fixed;
  for (const auto& p : poses) {
    const double h = 0.5 * p.pose.theta;
    f << std::setprecision(6) << p.utime * 1e-6 << ' ' << std::setprecision(6) << p.pose.x << ' ' << p.pose.y
      << " 0 0 0 " << std::setprecision(9) << std::sin(h) << ' ' << std::cos(h) << '\n';
  }
  if (!f) throw std::runtime_error(path + ": write failed");
}

std::vector<TimedPose> read_tum(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open trajectory");
  std::vector<TimedPose> out;
  std::string line;
  int lineno = 0;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double t, x, y, z, qx, qy, qz, qw;
    if (!(s >> t >> x >> y >> z >> qx >> qy >> qz >> qw))
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected 8 numbers");
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    out.push_back({static_cast<int64_t>(std::llround(t * 1e6)), {x, y, wrap_angle(yaw)}});
  }
  return out;
}

}  // namespace botlab
