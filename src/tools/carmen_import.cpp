#include "tools/carmen_import.hpp"

#include <algorithm>
#include <cmath>

#include "common/lcm_convert.hpp"

namespace botlab {

int64_t carmen_utime(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e6)); }

lidar_t carmen_laser_to_lidar(const CarmenLaser& l, int64_t utime, double sweep_time_s, double max_range_m) {
  const int n = static_cast<int>(l.ranges.size());
  lidar_t m;
  m.utime = utime;
  m.num_ranges = n;
  m.ranges.resize(n);
  m.thetas.resize(n);
  m.times.resize(n);
  m.intensities.assign(n, 0.0f);
  const double max_r = l.max_range > 0.0 ? l.max_range : max_range_m;
  const double step_us = n > 1 ? sweep_time_s * 1e6 / (n - 1) : 0.0;
  for (int i = 0; i < n; ++i) {
    const float r = l.ranges[i];
    m.ranges[i] = (std::isfinite(r) && r > 0.0f && r < max_r) ? r : 0.0f;
    // CARMEN angles are counter-clockwise; botlab's thetas are clockwise.
    m.thetas[i] = static_cast<float>(-(l.start_angle + i * l.angular_resolution));
    m.times[i] = utime + static_cast<int64_t>(std::llround(i * step_us));
    if (l.remissions.size() == l.ranges.size()) m.intensities[i] = l.remissions[i];
  }
  return m;
}

CarmenImporter::CarmenImporter(const CarmenImportOptions& options, LogWriter& out)
    : opt_(options), out_(out), synth_(options.synthetic_odometry.value_or(OdometryNoiseParams{}), options.seed) {}

void CarmenImporter::warn(const std::string& kind, const std::string& text) {
  if (warned_[kind]++ < opt_.max_warnings) stats_.warnings.push_back(text);
}

void CarmenImporter::add_line(const std::string& text, const std::string& where) {
  ++stats_.lines;
  const CarmenLine line = parse_carmen_line(text, opt_.parse);
  switch (line.kind) {
    case CarmenLineKind::kLaser: add_laser(line.laser, where); break;
    case CarmenLineKind::kOdom: add_odom(line.odom, where); break;
    case CarmenLineKind::kIgnored: ++stats_.ignored; break;
    case CarmenLineKind::kUnknown:
      ++stats_.unknown;
      warn("unknown", where + ": unknown line '" + line.name + "' skipped");
      break;
    case CarmenLineKind::kBad:
      ++stats_.bad;
      warn("bad", where + ": " + line.error + "; line skipped");
      break;
  }
}

void CarmenImporter::add_laser(const CarmenLaser& l, const std::string& where) {
  const int64_t utime = carmen_utime(l.time);
  if (utime <= last_scan_utime_) {
    ++stats_.scans_out_of_order;
    warn("scan-order", where + ": scan time " + std::to_string(l.time) + " s is not after the previous scan's; skipped");
    return;
  }
  if (l.ranges.empty()) {
    ++stats_.bad;
    warn("bad", where + ": laser line without beams; skipped");
    return;
  }
  last_scan_utime_ = utime;
  const TimedPose truth{utime, l.laser_pose};
  // Odometry and poses first, so a reader has them when the scan arrives.
  if (opt_.synthetic_odometry) {
    out_.write(opt_.channels.odometry, utime, odometry_to_msg({utime, synth_.next(l.laser_pose)}));
    ++stats_.odometry;
  } else if (opt_.odometry_source == CarmenOdometrySource::kLaserLines) {
    out_.write(opt_.channels.odometry, utime, odometry_to_msg({utime, l.odom_pose}));
    ++stats_.odometry;
  }
  if (opt_.write_true_pose) out_.write(opt_.channels.true_pose, utime, pose_to_msg(truth));
  if (opt_.write_slam_pose) out_.write(opt_.channels.slam_pose, utime, pose_to_msg(truth));
  const lidar_t scan = carmen_laser_to_lidar(l, utime, opt_.sweep_time_s, opt_.max_range_m);
  out_.write(opt_.channels.lidar, utime, scan);
  const int n = scan.num_ranges;
  stats_.min_beams = stats_.scans == 0 ? n : std::min(stats_.min_beams, n);
  stats_.max_beams = stats_.scans == 0 ? n : std::max(stats_.max_beams, n);
  if (stats_.scans == 0) stats_.first_utime = utime;
  stats_.last_utime = utime;
  ++stats_.scans;
}

void CarmenImporter::add_odom(const CarmenOdom& o, const std::string& where) {
  if (opt_.synthetic_odometry || opt_.odometry_source != CarmenOdometrySource::kOdomLines) {
    ++stats_.ignored;
    return;
  }
  const int64_t utime = carmen_utime(o.time);
  if (utime <= last_odom_utime_) {
    ++stats_.odom_out_of_order;
    warn("odom-order", where + ": ODOM time " + std::to_string(o.time) + " s is not after the previous one's; skipped");
    return;
  }
  last_odom_utime_ = utime;
  out_.write(opt_.channels.odometry, utime, odometry_to_msg({utime, o.pose}));
  ++stats_.odometry;
}

}  // namespace botlab
