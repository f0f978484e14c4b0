#include "sim/lidar.hpp"

#include <cmath>
#include <stdexcept>

namespace botlab {

SpinningLidar::SpinningLidar(const LidarParams& params, int64_t first_utime, uint32_t seed)
    : p_(params), first_utime_(first_utime), rng_(seed) {
  if (p_.beams_per_rev < 1 || !(p_.scan_rate_hz > 0) || !(p_.max_range > 0))
    throw std::invalid_argument("lidar: beams_per_rev, scan_rate_hz and max_range must be positive");
  period_us_ = static_cast<int64_t>(std::llround(1e6 / p_.scan_rate_hz));
  const int n = p_.beams_per_rev;
  cos_.resize(n);
  sin_.resize(n);
  for (int i = 0; i < n; ++i) {
    const double th = p_.theta_offset + 2.0 * M_PI * i / n;
    cos_[i] = std::cos(th);
    sin_[i] = std::sin(th);
  }
}

int64_t SpinningLidar::beam_utime(int64_t beam) const {
  const int64_t n = p_.beams_per_rev;
  return first_utime_ + (beam / n) * period_us_ + (beam % n) * period_us_ / n;
}

float SpinningLidar::measure(const Pose2D& pose, int i, const World& world) {
  // Direction pose.theta - theta_i, from the angle-difference identities and the precomputed table.
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double dx = c * cos_[i] + s * sin_[i];
  const double dy = s * cos_[i] - c * sin_[i];
  const double truth = world.cast_ray(pose.x, pose.y, dx, dy, p_.max_range);
  // Draw the noise for every beam, hit or not, so the random stream does not depend on the geometry.
  const double noise = gauss_(rng_);
  const bool dropped = uniform_(rng_) < p_.dropout_probability;
  if (truth < 0 || dropped) return 0.0f;
  const double r = truth + noise * (p_.range_sigma + p_.range_sigma_per_m * truth);
  if (r < p_.min_range || r > p_.max_range) return 0.0f;
  return static_cast<float>(r);
}

void SpinningLidar::advance(const TimedPose& a, const TimedPose& b, const World& world, std::vector<SimScan>* out) {
  const int n = p_.beams_per_rev;
  for (int64_t t = beam_utime(next_beam_); t <= b.utime; t = beam_utime(next_beam_)) {
    if (t <= a.utime) {  // a beam time before this interval (the lidar started late): skip it
      ++next_beam_;
      continue;
    }
    const int i = static_cast<int>(next_beam_ % n);
    if (i == 0) {
      current_.scan = LaserScan{};
      current_.scan.ranges.reserve(n);
      current_.scan.thetas.reserve(n);
      current_.scan.times.reserve(n);
    }
    const Pose2D pose = interpolate_at(a, b, t);
    if (i == 0) current_.true_start = {t, pose};
    current_.scan.ranges.push_back(measure(pose, i, world));
    current_.scan.thetas.push_back(static_cast<float>(p_.theta_offset + 2.0 * M_PI * i / n));
    current_.scan.times.push_back(t);
    ++next_beam_;
    if (i == n - 1) {
      current_.true_end = {t, pose};
      current_.scan.utime = t;
      if (static_cast<int>(current_.scan.size()) == n) out->push_back(std::move(current_));
      current_ = SimScan{};
    }
  }
}

}  // namespace botlab
