#include "common/stream_clock.hpp"

#include <algorithm>

namespace botlab {

const char* to_string(StampVerdict v) {
  switch (v) {
    case StampVerdict::kAccept: return "accept";
    case StampVerdict::kOutlier: return "outlier";
    case StampVerdict::kRestart: return "restart";
  }
  return "?";
}

bool StreamClock::plausible(int64_t from, int64_t from_arrival, int64_t stamp, int64_t arrival) const {
  // In double: both stamps are bounded by max_abs_utime, but arrival times are the caller's.
  const double elapsed = std::max(0.0, static_cast<double>(arrival) - static_cast<double>(from_arrival));
  const double lead = static_cast<double>(stamp) - static_cast<double>(from);
  return lead >= -static_cast<double>(params_.max_backward_us) &&
         lead <= static_cast<double>(params_.max_forward_us) + params_.max_rate * elapsed;
}

StampVerdict StreamClock::check(int64_t stamp, int64_t arrival) {
  if (stamp < 0 || stamp > params_.max_abs_utime) {
    ++outliers_;
    return StampVerdict::kOutlier;  // not a time: it neither counts as nor breaks a restart
  }
  if (!have_ref_ || plausible(ref_stamp_, ref_arrival_, stamp, arrival)) {
    if (!have_ref_ || stamp > ref_stamp_) {
      ref_stamp_ = stamp;
      ref_arrival_ = arrival;
    }
    have_ref_ = true;
    candidates_ = 0;  // the stream goes on: earlier outliers were not a restart
    ++accepted_;
    return StampVerdict::kAccept;
  }
  // An outlier. A run of them that agree with each other is the stream restarting elsewhere in time.
  const bool continues = candidates_ > 0 && stamp > cand_stamp_ && plausible(cand_stamp_, cand_arrival_, stamp, arrival);
  candidates_ = continues ? candidates_ + 1 : 1;
  cand_stamp_ = stamp;
  cand_arrival_ = arrival;
  if (candidates_ >= std::max(1, params_.confirm_count)) {
    ref_stamp_ = stamp;
    ref_arrival_ = arrival;
    candidates_ = 0;
    ++restarts_;
    ++accepted_;
    return StampVerdict::kRestart;
  }
  ++outliers_;
  return StampVerdict::kOutlier;
}

}  // namespace botlab
