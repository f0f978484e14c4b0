#pragma once
// The clock of the messages a process receives (the robot's, or the simulator's simulated time), seen from
// the process's own monotonic clock. Every message stamped at (about) its sending time bounds the offset
// from below: offset >= msg_utime - local_arrival_utime; the largest such value comes from the least
// delayed message, so now() = local + max_offset is the sender's present, late by at most that message's
// transport delay. Ages measured with it (now() - pose.utime) are then true ages, whatever the link delay,
// and without the two machines' clocks being set alike.
#include <cstdint>
#include <limits>

namespace botlab {

class ClockSync {
 public:
  // A message stamped msg_utime (sender's clock) arrived at local_utime (receiver's monotonic clock).
  void observe(int64_t msg_utime, int64_t local_utime) {
    // A stamp outside [0, 2^61] is corrupt (no clock reads that): ignored, so the sums below cannot overflow.
    if (msg_utime < 0 || msg_utime > kMaxUtime || local_utime < 0 || local_utime > kMaxUtime) return;
    const int64_t off = msg_utime - local_utime;
    // A sender clock that jumped back (a restarted simulator, a replayed log) resets the estimate.
    if (!valid_ || off > offset_ || off < offset_ - kResetUs) offset_ = off;
    valid_ = true;
  }
  bool valid() const { return valid_; }
  // The sender's present time.
  int64_t now(int64_t local_utime) const { return local_utime + offset_; }
  int64_t offset() const { return offset_; }

  static constexpr int64_t kResetUs = 10'000'000;  // an offset 10 s lower than the best is a clock jump
  static constexpr int64_t kMaxUtime = int64_t{1} << 61;  // 73,000 years of microseconds: sums stay in int64

 private:
  bool valid_ = false;
  int64_t offset_ = std::numeric_limits<int64_t>::min();
};

}  // namespace botlab
