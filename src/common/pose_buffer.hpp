#pragma once
// A time-ordered buffer of poses (odometry, ground truth, SLAM estimates) that answers "where was the
// robot at time t" by interpolation. Used wherever a pose at a scan or beam time is needed.
#include <cstddef>
#include <deque>
#include <optional>

#include "common/pose.hpp"

namespace botlab {

struct PoseBufferParams {
  std::size_t capacity = 20000;        // oldest poses are dropped beyond this many
  int64_t max_extrapolation_us = 0;    // how far past the ends a query may be answered (clamped)
};

class PoseBuffer {
 public:
  explicit PoseBuffer(PoseBufferParams params = {}) : params_(params) {}

  // Adds a pose. Returns false (and keeps nothing) if its time is not after the newest pose's.
  bool add(const TimedPose& p);
  // The interpolated pose at t, or nothing when t lies outside the buffer by more than
  // max_extrapolation_us (within that margin the end pose is returned).
  std::optional<Pose2D> at(int64_t t) const;

  bool empty() const { return poses_.empty(); }
  std::size_t size() const { return poses_.size(); }
  const TimedPose& front() const { return poses_.front(); }
  const TimedPose& back() const { return poses_.back(); }
  const std::deque<TimedPose>& poses() const { return poses_; }
  void clear() { poses_.clear(); }
  // Drops poses older than t, keeping one at or before t so that t stays answerable.
  void drop_before(int64_t t);

 private:
  PoseBufferParams params_;
  std::deque<TimedPose> poses_;
};

}  // namespace botlab
