#include "robot/rplidar_msg.hpp"

namespace botlab::rplidar {

lidar_t revolution_to_msg(const Revolution& rev) {
  lidar_t m;
  const std::size_t n = rev.beams.size();
  m.num_ranges = static_cast<int32_t>(n);
  m.utime = n > 0 ? rev.beams.front().time_us : 0;
  m.ranges.resize(n);
  m.thetas.resize(n);
  m.times.resize(n);
  m.intensities.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Beam& b = rev.beams[i];
    m.ranges[i] = static_cast<float>(b.range_m);
    m.thetas[i] = static_cast<float>(b.angle_rad);
    m.times[i] = b.time_us;
    m.intensities[i] = static_cast<float>(b.quality);
  }
  return m;
}

}  // namespace botlab::rplidar
