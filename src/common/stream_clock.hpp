#pragma once
// The clock of one live message stream (a channel's utime stamps), checked where the messages enter.
// A single message stamped far from the recent stream -- 2^62 us, zero, a random body that happens to
// decode -- must not become the reference every later message is compared with: consumers that keep
// "the newest stamp" (scan order, pose buffers, clock offsets, staleness) would otherwise reject the
// whole honest stream after it, or trust the outlier forever. StreamClock classifies each stamp against
// the newest accepted one, allowing for the arrival time elapsed since (a paused stream resumes later, a
// replay runs faster than real time):
//   kAccept  - plausible (possibly a little late: consumers still apply their own ordering rules);
//   kOutlier - far off in either direction: counted, never the reference;
//   kRestart - the stream truly restarted (a replayed log, a rebooted robot): confirm_count consecutive
//              outliers that agree with each other (strictly forward, each plausible from the previous).
//              The message is accepted as the new reference; the caller resets its per-stream state.
// Pure: stamps and arrival times are inputs (arrival on any clock that advances in real time; offline,
// the log's event times).
#include <cstdint>
#include <map>
#include <string>

namespace botlab {

struct StreamClockParams {
  // A stamp may lag the newest accepted one by this much and still be accepted (reordering, a stale
  // duplicate: the consumer's own "not after the newest" rule decides what to do with it).
  int64_t max_backward_us = 5'000'000;
  // A stamp may lead the newest by this much plus max_rate times the arrival time elapsed since that
  // newest message arrived (lcm-logplayer replays at up to --speed 8 and more; a pause of any length
  // then resumes without a restart).
  int64_t max_forward_us = 5'000'000;
  double max_rate = 20.0;
  // Consecutive mutually consistent outliers that make a restart ("a short confirmation": 0.1 s of
  // 50 Hz odometry, 1 s of 5 Hz scans).
  int confirm_count = 5;
  // Stamps outside [0, max_abs_utime] are no clock's reading (2^61 us is 73,000 years): always outliers,
  // and never restart candidates.
  int64_t max_abs_utime = int64_t{1} << 61;
};

enum class StampVerdict { kAccept, kOutlier, kRestart };
const char* to_string(StampVerdict v);

class StreamClock {
 public:
  explicit StreamClock(StreamClockParams params = {}) : params_(params) {}

  // Classifies a message stamped `stamp` that arrived at `arrival_utime`.
  StampVerdict check(int64_t stamp, int64_t arrival_utime);

  bool has_reference() const { return have_ref_; }
  int64_t reference() const { return ref_stamp_; }  // the newest accepted stamp
  int64_t accepted() const { return accepted_; }
  int64_t outliers() const { return outliers_; }    // messages classified kOutlier
  int64_t restarts() const { return restarts_; }
  const StreamClockParams& params() const { return params_; }

 private:
  // Whether `stamp` arriving at `arrival` is plausible after a message stamped `from` that arrived at
  // `from_arrival`.
  bool plausible(int64_t from, int64_t from_arrival, int64_t stamp, int64_t arrival) const;

  StreamClockParams params_;
  bool have_ref_ = false;
  int64_t ref_stamp_ = 0, ref_arrival_ = 0;
  int candidates_ = 0;  // consecutive consistent outliers so far
  int64_t cand_stamp_ = 0, cand_arrival_ = 0;
  int64_t accepted_ = 0, outliers_ = 0, restarts_ = 0;
};

// One StreamClock per channel, for the live adapters (each channel is its own stream: SLAM_POSE and
// SLAM_MAP may come from different processes, on different clocks).
class ChannelClocks {
 public:
  explicit ChannelClocks(StreamClockParams params = {}) : params_(params) {}
  StampVerdict check(const std::string& channel, int64_t stamp, int64_t arrival_utime) {
    return clocks_.try_emplace(channel, params_).first->second.check(stamp, arrival_utime);
  }
  // The channel's clock (nullptr before its first message).
  const StreamClock* clock(const std::string& channel) const {
    const auto it = clocks_.find(channel);
    return it == clocks_.end() ? nullptr : &it->second;
  }
  int64_t outliers() const {
    int64_t n = 0;
    for (const auto& c : clocks_) n += c.second.outliers();
    return n;
  }
  int64_t restarts() const {
    int64_t n = 0;
    for (const auto& c : clocks_) n += c.second.restarts();
    return n;
  }

 private:
  StreamClockParams params_;
  std::map<std::string, StreamClock> clocks_;
};

}  // namespace botlab
