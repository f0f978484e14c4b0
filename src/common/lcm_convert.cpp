#include "common/lcm_convert.hpp"

#include <algorithm>
#include <cmath>

#include "common/angles.hpp"
#include "common/time_utils.hpp"

namespace botlab {

ScanMessage scan_message_from_msg(const lidar_t& m) {
  return {m.utime, m.num_ranges, m.ranges, m.thetas, m.times, m.intensities};
}

bool scan_from_msg(const lidar_t& msg, const ScanImportParams& params, LaserScan* out, std::string* error) {
  return scan_from_message(scan_message_from_msg(msg), params, out, error);
}

lidar_t scan_to_msg(const LaserScan& s) {
  lidar_t m;
  m.utime = s.utime;
  m.num_ranges = static_cast<int32_t>(s.size());
  m.ranges = s.ranges;
  m.thetas = s.thetas;
  m.times = s.times;
  m.intensities.assign(s.size(), 0.0f);
  return m;
}

ScanStampCheck detect_scan_stamp(const std::vector<int64_t>& scan_latency_us,
                                 const std::vector<int64_t>& odometry_latency_us, double scan_period_s) {
  ScanStampCheck c;
  constexpr std::size_t kMinMessages = 5;
  constexpr int64_t kRealLatencyUs = 1000;
  if (scan_latency_us.size() < kMinMessages || odometry_latency_us.size() < kMinMessages || !(scan_period_s > 0))
    return c;
  bool real = false;
  for (int64_t l : odometry_latency_us) real = real || l >= kRealLatencyUs || l <= -kRealLatencyUs;
  if (!real) return c;
  const int64_t scan_min = *std::min_element(scan_latency_us.begin(), scan_latency_us.end());
  const int64_t odom_min = *std::min_element(odometry_latency_us.begin(), odometry_latency_us.end());
  c.scan_min_latency_s = 1e-6 * static_cast<double>(scan_min);
  c.odometry_min_latency_s = 1e-6 * static_cast<double>(odom_min);
  c.decided = true;
  c.start_offset_s = c.scan_min_latency_s - c.odometry_min_latency_s < 0.5 * scan_period_s ? -1.0 : 0.0;
  return c;
}

pose_xyt_t pose_to_msg(const TimedPose& p) {
  pose_xyt_t m;
  m.utime = p.utime;
  m.x = static_cast<float>(p.pose.x);
  m.y = static_cast<float>(p.pose.y);
  m.theta = static_cast<float>(p.pose.theta);
  return m;
}

odometry_t odometry_to_msg(const TimedPose& p) {
  odometry_t m;
  m.utime = p.utime;
  m.x = static_cast<float>(p.pose.x);
  m.y = static_cast<float>(p.pose.y);
  m.theta = static_cast<float>(p.pose.theta);
  return m;
}

}  // namespace botlab
