#include "slam/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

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
  // The matched pairs first (the alignment needs the first, or all of them).
  std::vector<TimedPose> est;
  std::vector<Pose2D> from, to;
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
    est.push_back(e);
    from.push_back(e.pose);
    to.push_back(t);
  }
  if (!est.empty() && params.best_fit) {
    r.alignment = best_fit_alignment(from, to);
  } else if (!est.empty() && params.align_start) {
    // The rigid transform that puts the first estimate on the first truth.
    r.alignment = compose(to.front(), inverse(from.front()));
  }
  for (std::size_t i = 0; i < est.size(); ++i) {
    PoseError pe;
    pe.utime = est[i].utime;
    pe.estimate = compose(r.alignment, est[i].pose);
    pe.truth = to[i];
    pe.position_m = distance(pe.estimate, to[i]);
    pe.heading_rad = std::fabs(angle_diff(pe.estimate.theta, to[i].theta));
    r.per_pose.push_back(pe);
  }
  r.stats = error_stats(r.per_pose);
  return r;
}

Pose2D best_fit_alignment(const std::vector<Pose2D>& from, const std::vector<Pose2D>& to) {
  const std::size_t n = std::min(from.size(), to.size());
  if (n < 2) return {};
  double fx = 0, fy = 0, tx = 0, ty = 0;
  for (std::size_t i = 0; i < n; ++i) fx += from[i].x, fy += from[i].y, tx += to[i].x, ty += to[i].y;
  fx /= n, fy /= n, tx /= n, ty /= n;
  double dot = 0, cross = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ax = from[i].x - fx, ay = from[i].y - fy, bx = to[i].x - tx, by = to[i].y - ty;
    dot += ax * bx + ay * by;
    cross += ax * by - ay * bx;
  }
  const double th = std::atan2(cross, dot);
  const double c = std::cos(th), s = std::sin(th);
  return {tx - (c * fx - s * fy), ty - (s * fx + c * fy), wrap_angle(th)};
}

namespace {

// Yaw rate and speed of a trajectory at t by central differences over +- h; false without poses there.
bool rates_at(const std::vector<TimedPose>& v, int64_t t, int64_t h, double* yaw_rate, double* speed) {
  constexpr int64_t kAnyGap = int64_t{1} << 40;  // the caller chose the span; gaps are interpolated
  Pose2D a, b;
  if (!truth_at(v, t - h, kAnyGap, &a) || !truth_at(v, t + h, kAnyGap, &b)) return false;
  const double dt = 2e-6 * static_cast<double>(h);
  *yaw_rate = angle_diff(b.theta, a.theta) / dt;
  *speed = distance(a, b) / dt;
  return true;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= n, mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

}  // namespace

TimeOffsetEstimate estimate_time_offset(const std::vector<TimedPose>& reference, const std::vector<TimedPose>& truth,
                                        const TimeOffsetParams& p) {
  TimeOffsetEstimate r;
  if (reference.size() < 2 || truth.size() < 2 || !(p.step_s > 0) || !(p.sample_step_s > 0) ||
      !(p.max_offset_s >= p.min_offset_s))
    return r;
  const auto h = static_cast<int64_t>(std::llround(p.rate_half_window_s * 1e6));
  const auto lo = static_cast<int64_t>(std::llround(p.min_offset_s * 1e6));
  const auto hi = static_cast<int64_t>(std::llround(p.max_offset_s * 1e6));
  const auto step = static_cast<int64_t>(std::llround(p.sample_step_s * 1e6));
  // The reference times compared: moving, and with truth around them at every offset searched, so
  // every offset is scored on the same samples.
  std::vector<int64_t> times;
  std::vector<double> ref_w, ref_v;
  const int64_t t0 = std::max(reference.front().utime + h, truth.front().utime + h - lo);
  const int64_t t1 = std::min(reference.back().utime - h, truth.back().utime - h - hi);
  for (int64_t t = t0; t <= t1; t += step) {
    double w = 0, v = 0;
    if (!rates_at(reference, t, h, &w, &v)) continue;
    if (std::fabs(w) < p.min_yaw_rate_rad_s && v < p.min_speed_m_s) continue;
    times.push_back(t);
    ref_w.push_back(w);
    ref_v.push_back(v);
  }
  if (static_cast<int>(times.size()) < p.min_samples) return r;
  r.samples = static_cast<int64_t>(times.size());
  std::vector<double> w(times.size()), v(times.size());
  auto score_at = [&](int64_t off, double* cw, double* cv) {
    for (std::size_t i = 0; i < times.size(); ++i) rates_at(truth, times[i] + off, h, &w[i], &v[i]);
    *cw = correlation(ref_w, w);
    *cv = p.use_speed ? correlation(ref_v, v) : 0.0;
    return *cw + *cv;
  };
  const auto dstep = static_cast<int64_t>(std::llround(p.step_s * 1e6));
  double best = -1e9;
  for (int64_t off = lo; off <= hi; off += std::max<int64_t>(dstep, 1)) {
    double cw = 0, cv = 0;
    const double s = score_at(off, &cw, &cv);
    if (s > best) {
      best = s;
      r.offset_s = 1e-6 * static_cast<double>(off);
      r.yaw_rate_correlation = cw;
      r.speed_correlation = cv;
    }
  }
  if (lo <= 0 && hi >= 0) score_at(0, &r.yaw_rate_correlation_at_zero, &r.speed_correlation_at_zero);
  r.valid = true;
  return r;
}

std::vector<TimedPose> restamp_constant_rate(const std::vector<TimedPose>& poses, double* period_s) {
  std::vector<TimedPose> out = poses;
  const std::size_t n = poses.size();
  if (period_s) *period_s = 0.0;
  if (n < 2) return out;
  // Least-squares line stamp = a + b k, in double relative to the first stamp (no int64 overflow).
  double mk = 0, mt = 0;
  for (std::size_t k = 0; k < n; ++k) mk += k, mt += static_cast<double>(poses[k].utime - poses[0].utime);
  mk /= n, mt /= n;
  double skt = 0, skk = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double dk = k - mk;
    skt += dk * (static_cast<double>(poses[k].utime - poses[0].utime) - mt);
    skk += dk * dk;
  }
  const double b = skt / skk;
  const double a = mt - b * mk;
  for (std::size_t k = 0; k < n; ++k) out[k].utime = poses[0].utime + static_cast<int64_t>(std::llround(a + b * k));
  if (period_s) *period_s = 1e-6 * b;
  return out;
}

std::vector<TimedPose> follow_clock_drift(const std::vector<TimedPose>& reference, const std::vector<TimedPose>& truth,
                                          const ClockDriftParams& p, ClockDrift* drift) {
  ClockDrift d;
  const TimeOffsetEstimate whole = estimate_time_offset(reference, truth, p.offset);
  if (!whole.valid || reference.empty() || !(p.spacing_s > 0) || !(p.window_s > 0)) {
    if (drift) *drift = d;
    return truth;
  }
  TimeOffsetParams w = p.offset;
  w.min_offset_s = whole.offset_s - p.search_s;
  w.max_offset_s = whole.offset_s + p.search_s;
  const auto half = static_cast<int64_t>(std::llround(0.5e6 * p.window_s));
  const auto spacing = static_cast<int64_t>(std::llround(1e6 * p.spacing_s));
  std::vector<TimedPose> window;
  for (int64_t c = reference.front().utime + half; c <= reference.back().utime - half; c += spacing) {
    window.clear();
    for (const TimedPose& q : reference)
      if (q.utime >= c - half && q.utime <= c + half) window.push_back(q);
    const TimeOffsetEstimate e = estimate_time_offset(window, truth, w);
    if (e.valid) d.lag_at.push_back({c, e.offset_s});
  }
  if (d.lag_at.empty()) {
    if (drift) *drift = d;
    return truth;
  }
  d.valid = true;
  d.min_lag_s = d.max_lag_s = d.lag_at.front().second;
  for (const auto& [t, l] : d.lag_at) d.min_lag_s = std::min(d.min_lag_s, l), d.max_lag_s = std::max(d.max_lag_s, l);
  // The lag at reference time t: linear between the window centres, constant beyond them.
  auto lag_at = [&](double t) {
    const auto& v = d.lag_at;
    if (t <= static_cast<double>(v.front().first)) return v.front().second;
    if (t >= static_cast<double>(v.back().first)) return v.back().second;
    const auto it = std::lower_bound(v.begin(), v.end(), t, [](const auto& a, double u) { return a.first < u; });
    const auto& b = *it;
    const auto& a = *(it - 1);
    const double f = (t - static_cast<double>(a.first)) / static_cast<double>(b.first - a.first);
    return a.second + f * (b.second - a.second);
  };
  std::vector<TimedPose> out;
  for (const TimedPose& q : truth) {
    // t + lag(t) = s by fixed-point iteration (the lag changes far slower than time passes).
    const auto s = static_cast<double>(q.utime);
    double t = s - 1e6 * whole.offset_s;
    for (int i = 0; i < 5; ++i) t = s - 1e6 * lag_at(t);
    const auto stamp = static_cast<int64_t>(std::llround(t));
    if (out.empty() || stamp > out.back().utime) out.push_back({stamp, q.pose});
  }
  if (drift) *drift = d;
  return out;
}

}  // namespace botlab
