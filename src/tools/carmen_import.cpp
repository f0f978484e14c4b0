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
  if (utime < last_scan_utime_) {
    ++stats_.scans_out_of_order;
    warn("scan-order", where + ": scan time " + std::to_string(l.time) + " s is before the previous scan's; skipped");
    return;
  }
  if (l.ranges.empty()) {
    ++stats_.bad;
    warn("bad", where + ": laser line without beams; skipped");
    return;
  }
  if (utime == last_scan_utime_) {
    // The same stamp as the scan before (a log printed with too few digits): kept, placed in time when
    // the next distinct stamp shows the span.
    if (stats_.scans_restamped++ == 0)
      warn("stamp-shared", where + ": scan time " + std::to_string(l.time) +
                               " s repeats the previous scan's; such scans are kept in file order and spread "
                               "between the surrounding distinct stamps (the count is in the output)");
  } else {
    close_group(utime);
    last_scan_utime_ = utime;
  }
  held_.push_back({true, l, CarmenOdom{}, utime});
  ++group_scans_;
  ++stats_.scans;
  if (opt_.synthetic_odometry || opt_.odometry_source == CarmenOdometrySource::kLaserLines) ++stats_.odometry;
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
  ++stats_.odometry;
  // While scans are held, ODOM waits with them so that the log stays in time order.
  if (held_.empty()) write_odom(o, utime);
  else held_.push_back({false, CarmenLaser{}, o, utime});
}

void CarmenImporter::close_group(int64_t next_utime) {
  if (held_.empty()) return;
  const int64_t t0 = last_scan_utime_;
  const int n = group_scans_;
  double interval = 0.0;
  if (next_utime >= 0 && next_utime > t0) {
    interval = static_cast<double>(next_utime - t0) / n;
    last_interval_us_ = interval;
  } else {
    interval = last_interval_us_ > 0.0 ? last_interval_us_ : opt_.duplicate_stamp_period_s * 1e6;
  }
  interval = std::max(interval, 1.0);  // distinct microseconds, even for a group denser than the clock
  int k = 0;
  for (Held& h : held_)
    if (h.scan) h.utime = t0 + static_cast<int64_t>(std::llround(k++ * interval));
  std::stable_sort(held_.begin(), held_.end(), [](const Held& a, const Held& b) { return a.utime < b.utime; });
  for (const Held& h : held_) {
    if (h.scan) write_scan(h.laser, h.utime);
    else write_odom(h.odom, h.utime);
  }
  held_.clear();
  group_scans_ = 0;
}

void CarmenImporter::finish() { close_group(-1); }

CarmenImporter::~CarmenImporter() {
  try {
    finish();
  } catch (...) {
    // A destructor must not throw; callers that want the error call finish() themselves.
  }
}

void CarmenImporter::write_scan(const CarmenLaser& l, int64_t utime) {
  const TimedPose truth{utime, l.laser_pose};
  // Odometry and poses first, so a reader has them when the scan arrives.
  if (opt_.synthetic_odometry) {
    out_.write(opt_.channels.odometry, utime, odometry_to_msg({utime, synth_.next(l.laser_pose)}));
  } else if (opt_.odometry_source == CarmenOdometrySource::kLaserLines) {
    out_.write(opt_.channels.odometry, utime, odometry_to_msg({utime, l.odom_pose}));
  }
  if (opt_.write_true_pose) out_.write(opt_.channels.true_pose, utime, pose_to_msg(truth));
  if (opt_.write_slam_pose) out_.write(opt_.channels.slam_pose, utime, pose_to_msg(truth));
  const lidar_t scan = carmen_laser_to_lidar(l, utime, opt_.sweep_time_s, opt_.max_range_m);
  out_.write(opt_.channels.lidar, utime, scan);
  const int n = scan.num_ranges;
  const bool first = written_scans_++ == 0;
  stats_.min_beams = first ? n : std::min(stats_.min_beams, n);
  stats_.max_beams = first ? n : std::max(stats_.max_beams, n);
  if (first) stats_.first_utime = utime;
  stats_.last_utime = utime;
}

void CarmenImporter::write_odom(const CarmenOdom& o, int64_t utime) {
  out_.write(opt_.channels.odometry, utime, odometry_to_msg({utime, o.pose}));
}

}  // namespace botlab
