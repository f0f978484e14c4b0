#include "slam/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "common/angles.hpp"

namespace botlab {

bool truth_at(const std::vector<TimedPose>& truth, int64_t t, int64_t max_gap_us, Pose2D* out) {
  if (truth.empty() || t < truth.front().utime || t > truth.back().utime) return false;
  const auto it = std::lower_bound(truth.begin(), truth.end(), t,
                                   [](const TimedPose& p, int64_t u) { return p.utime < u; });
  if (it->utime == t) {
    *out = it->pose;
    return true;
  }
  const TimedPose& b = *it;
  const TimedPose& a = *(it - 1);  // it != begin: t > front().utime
  if (b.utime - a.utime > max_gap_us) return false;
  *out = interpolate_at(a, b, t);
  return true;
}

ErrorStats error_stats(const std::vector<PoseError>& errors) {
  ErrorStats s;
  s.count = static_cast<int64_t>(errors.size());
  if (errors.empty()) return s;
  double sum = 0, sq = 0, hsum = 0, hsq = 0;
  for (const PoseError& e : errors) {
    sum += e.position_m;
    sq += e.position_m * e.position_m;
    hsum += e.heading_rad;
    hsq += e.heading_rad * e.heading_rad;
    s.max_m = std::max(s.max_m, e.position_m);
    s.max_heading_rad = std::max(s.max_heading_rad, e.heading_rad);
  }
  const double n = static_cast<double>(errors.size());
  s.mean_m = sum / n;
  s.rmse_m = std::sqrt(sq / n);
  s.mean_heading_rad = hsum / n;
  s.rmse_heading_rad = std::sqrt(hsq / n);
  return s;
}

TrajectoryErrors trajectory_errors(const std::vector<TimedPose>& estimate, const std::vector<TimedPose>& truth,
                                   const TrajectoryErrorParams& params) {
  TrajectoryErrors r;
  bool aligned = false;
  int64_t last_t = 0;
  bool have_last = false;
  for (const TimedPose& e : estimate) {
    if (have_last && e.utime <= last_t) continue;  // out of order or repeated
    last_t = e.utime;
    have_last = true;
    Pose2D t;
    if (!truth_at(truth, e.utime + params.truth_time_offset_us, params.max_truth_gap_us, &t)) {
      ++r.unmatched;
      continue;
    }
    if (!aligned) {
      // The rigid transform that puts the first estimate on the first truth.
      if (params.align_start) r.alignment = compose(t, inverse(e.pose));
      aligned = true;
    }
    PoseError pe;
    pe.utime = e.utime;
    pe.estimate = compose(r.alignment, e.pose);
    pe.truth = t;
    pe.position_m = distance(pe.estimate, t);
    pe.heading_rad = std::fabs(angle_diff(pe.estimate.theta, t.theta));
    r.per_pose.push_back(pe);
  }
  r.stats = error_stats(r.per_pose);
  return r;
}

}  // namespace botlab
