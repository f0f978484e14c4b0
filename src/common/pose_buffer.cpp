#include "common/pose_buffer.hpp"

#include <algorithm>

namespace botlab {

bool PoseBuffer::add(const TimedPose& p) {
  if (!poses_.empty() && p.utime <= poses_.back().utime) return false;
  poses_.push_back(p);
  while (poses_.size() > params_.capacity) poses_.pop_front();
  return true;
}

std::optional<Pose2D> PoseBuffer::at(int64_t t) const {
  if (poses_.empty()) return std::nullopt;
  if (t <= poses_.front().utime) {
    if (poses_.front().utime - t > params_.max_extrapolation_us) return std::nullopt;
    return poses_.front().pose;
  }
  if (t >= poses_.back().utime) {
    if (t - poses_.back().utime > params_.max_extrapolation_us) return std::nullopt;
    return poses_.back().pose;
  }
  auto hi = std::lower_bound(poses_.begin(), poses_.end(), t,
                             [](const TimedPose& p, int64_t v) { return p.utime < v; });
  auto lo = hi - 1;
  return interpolate_at(*lo, *hi, t);
}

void PoseBuffer::drop_before(int64_t t) {
  while (poses_.size() > 1 && poses_[1].utime <= t) poses_.pop_front();
}

}  // namespace botlab
