#include "common/scan_import.hpp"

#include <cmath>

#include "common/angles.hpp"

namespace botlab {

namespace {
// The angle the beams sweep, summed over consecutive beams (wraps at +-pi do not count).
double angular_span(const std::vector<float>& thetas) {
  double sum = 0.0;
  for (std::size_t i = 1; i < thetas.size(); ++i) sum += std::fabs(wrap_angle(static_cast<double>(thetas[i]) - thetas[i - 1]));
  return sum;
}
}  // namespace

bool scan_from_message(const ScanMessage& msg, const ScanImportParams& p, LaserScan* out, std::string* error) {
  const int n = msg.num_ranges;
  if (n <= 0) {
    if (error) *error = "lidar_t.num_ranges is " + std::to_string(n) + " (no beams)";
    return false;
  }
  // Every array, intensities too: a message whose arrays disagree with num_ranges cannot be encoded
  // (lcm-gen writes num_ranges elements of each) and was not built by a driver that knew its beams.
  if (msg.ranges.size() != static_cast<size_t>(n) || msg.thetas.size() != static_cast<size_t>(n) ||
      msg.times.size() != static_cast<size_t>(n) || msg.intensities.size() != static_cast<size_t>(n)) {
    if (error)
      *error = "lidar_t arrays do not match num_ranges " + std::to_string(n) + " (ranges " +
               std::to_string(msg.ranges.size()) + ", thetas " + std::to_string(msg.thetas.size()) + ", times " +
               std::to_string(msg.times.size()) + ", intensities " + std::to_string(msg.intensities.size()) + ")";
    return false;
  }
  // Far beyond any clock (2^62 us is 146,000 years): garbage, and times derived from it would overflow.
  constexpr int64_t kMaxAbsUtime = int64_t{1} << 62;
  if (msg.utime > kMaxAbsUtime || msg.utime < -kMaxAbsUtime) {
    if (error) *error = "lidar_t.utime " + std::to_string(msg.utime) + " is not a time";
    return false;
  }
  out->utime = msg.utime;
  out->ranges.resize(n);
  out->thetas.resize(n);
  out->times.resize(n);
  for (int i = 0; i < n; ++i) {
    const float r = msg.ranges[i];
    const bool valid = std::isfinite(r) && r >= p.min_range_m && r <= p.max_range_m;
    out->ranges[i] = valid ? r : 0.0f;
    const float th = msg.thetas[i];
    out->thetas[i] = std::isfinite(th) ? th : 0.0f;
    if (!std::isfinite(th)) out->ranges[i] = 0.0f;
  }
  bool monotonic = true;
  for (int i = 1; i < n; ++i) monotonic = monotonic && msg.times[i] >= msg.times[i - 1];
  // Differences in double: times from a corrupt message can be far enough apart to overflow int64.
  const double span = static_cast<double>(msg.times[n - 1]) - static_cast<double>(msg.times[0]);
  const bool respread = !monotonic || span < 1e6 * p.min_time_span_s || span > 4e6 * p.scan_period_s;
  const double period_us = respread && angular_span(out->thetas) < p.min_revolution_span_rad ? 0.0 : p.scan_period_s * 1e6;
  const double start = static_cast<double>(msg.utime) + p.start_offset_s * period_us;
  const double clock_offset = static_cast<double>(msg.times[0]) - static_cast<double>(msg.utime);
  if (!respread && std::fabs(clock_offset) <= 1e6 * p.max_clock_offset_s) {
    for (int i = 0; i < n; ++i) out->times[i] = msg.times[i];
  } else if (!respread) {
    // Another clock: keep the measured spacing (span is small here, so no overflow), start at `start`.
    const auto first = static_cast<int64_t>(std::llround(start));
    for (int i = 0; i < n; ++i) out->times[i] = first + (msg.times[i] - msg.times[0]);
  } else {
    for (int i = 0; i < n; ++i) {
      const double frac = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
      out->times[i] = static_cast<int64_t>(std::llround(start + frac * period_us));
    }
  }
  return true;
}

}  // namespace botlab
