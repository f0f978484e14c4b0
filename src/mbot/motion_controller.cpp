#include "mbot/motion_controller.hpp"

#include <algorithm>
#include <cmath>

namespace botlab {
namespace {

double clampd(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

// Moves `from` toward `to` by at most `step`.
double approach(double from, double to, double step) { return from + clampd(to - from, -step, step); }

double project(const Pose2D& p, const Pose2D& a, const Pose2D& b, double* t_out) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0.0 ? clampd(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 1.0;
  *t_out = t;
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

}  // namespace

ParamSchema controller_param_schema(ControllerParams* p) {
  const ParamRange any_angle = between(-3.2, 3.2);
  ParamSchema s;
  s.add("max_v", &p->max_v, "forward speed limit, m/s", positive())
      .add("max_w", &p->max_w, "turn rate limit, rad/s", positive())
      .add("max_accel", &p->max_accel, "speed-up limit, m/s^2", positive())
      .add("max_decel", &p->max_decel, "slow-down limit while following, m/s^2", positive())
      .add("max_ang_accel", &p->max_ang_accel, "turn-rate change limit, rad/s^2", positive())
      .add("stop_decel", &p->stop_decel, "braking with no path or a stale pose, m/s^2", positive())
      .add("approach_decel", &p->approach_decel, "deceleration profile before the goal and held corners, m/s^2",
           positive())
      .add("corner_speed", &p->corner_speed, "speed through a held corner turned while moving, m/s", non_negative())
      .add("min_v", &p->min_v, "creep speed for the last centimetres, m/s", non_negative())
      .add("lookahead_min_m", &p->lookahead_min_m, "shortest pure-pursuit lookahead, m", positive())
      .add("lookahead_time_s", &p->lookahead_time_s, "lookahead growth with speed, s", non_negative())
      .add("lookahead_max_m", &p->lookahead_max_m, "longest lookahead, m", positive())
      .add("sharp_corner_rad", &p->sharp_corner_rad, "a vertex turning more than this holds the carrot, rad",
           between(0.0, 3.2))
      .add("corner_pass_m", &p->corner_pass_m, "the carrot leaves a held corner within this, m", positive())
      .add("turn_in_place_rad", &p->turn_in_place_rad, "heading error that starts a turn in place, rad",
           between(0.0, 3.2))
      .add("turn_resume_rad", &p->turn_resume_rad, "heading error that ends a turn in place, rad", between(0.0, 3.2))
      .add("heading_gain", &p->heading_gain, "turn rate per heading error when turning in place, 1/s", positive())
      .add("goal_tolerance_m", &p->goal_tolerance_m, "the goal is reached within this, m", positive())
      .add("rearm_m", &p->rearm_m, "drift from a reached goal that re-engages, m", positive())
      .add("final_heading_tolerance_rad", &p->final_heading_tolerance_rad,
           "turn to the last pose's heading within this at the goal (<= 0: ignore it), rad", any_angle)
      .add("pose_timeout_s", &p->pose_timeout_s, "stop when the pose is older than this (by its utime), s",
           positive())
      .add("max_prediction_s", &p->max_prediction_s, "carry the pose forward along the commands up to this, s",
           non_negative())
      .add("blocked_time_s", &p->blocked_time_s, "pushing without moving this long is a contact (<= 0: off), s")
      .add("blocked_min_v", &p->blocked_min_v, "commanded speed that counts as pushing, m/s", non_negative())
      .add("blocked_distance_m", &p->blocked_distance_m, "moving less than this while pushing is blocked, m",
           non_negative())
      .add("backoff_speed", &p->backoff_speed, "backing-off speed after a contact, m/s", positive())
      .add("backoff_distance_m", &p->backoff_distance_m, "backing-off distance, m", non_negative())
      .add("backoff_timeout_s", &p->backoff_timeout_s, "longest back-off, s", non_negative())
      .add("max_dt_s", &p->max_dt_s, "longer gaps between control steps count as this, s", positive());
  return s;
}

const char* to_string(ControllerMode m) {
  switch (m) {
    case ControllerMode::kIdle: return "idle";
    case ControllerMode::kStalePose: return "stale-pose";
    case ControllerMode::kDriving: return "driving";
    case ControllerMode::kTurning: return "turning";
    case ControllerMode::kAligning: return "aligning";
    case ControllerMode::kReached: return "reached";
    case ControllerMode::kBackingOff: return "backing-off";
  }
  return "?";
}

Pose2D unicycle_step(const Pose2D& p, double v, double w, double dt) {
  if (std::fabs(w) < 1e-9) return {p.x + v * dt * std::cos(p.theta), p.y + v * dt * std::sin(p.theta), p.theta};
  const double r = v / w, th = p.theta + w * dt;
  return {p.x + r * (std::sin(th) - std::sin(p.theta)), p.y - r * (std::cos(th) - std::cos(p.theta)),
          wrap_angle(th)};
}

MotionController::MotionController(const ControllerParams& params) : p_(params) {}

void MotionController::set_path(const std::vector<Pose2D>& path) {
  std::vector<Pose2D> clean;
  // Consecutive duplicates (planners repeat the start) make zero-length segments: drop them.
  for (const Pose2D& q : path)
    if (clean.empty() || distance(clean.back(), q) > 1e-4) clean.push_back(q);
    else clean.back() = q;
  if (clean.size() == 1) clean.push_back(clean.front());  // one pose: drive to it
  // The same path sent again (a planner republishing it) keeps the progress made along it: restarting
  // would send the robot back to corners it has already passed.
  const bool same = clean.size() == path_.size() &&
                    std::equal(clean.begin(), clean.end(), path_.begin(), [](const Pose2D& a, const Pose2D& b) {
                      return distance(a, b) < 1e-6 && std::fabs(angle_diff(a.theta, b.theta)) < 1e-6;
                    });
  if (same) return;
  path_ = std::move(clean);
  seg_ = 0;
  along_ = 0.0;
  passed_vertex_ = 0;
  reached_ = false;
  turning_ = false;
}

void MotionController::set_pose(const TimedPose& pose) {
  TimedPose p = pose;
  p.utime += static_cast<int64_t>(std::llround(p_.pose_time_offset_s * 1e6));
  if (has_pose_ && p.utime < pose_.utime) return;  // an older estimate arriving late changes nothing
  pose_ = p;
  has_pose_ = true;
}

void MotionController::restart_clock() {
  has_pose_ = false;
  history_.clear();
  last_step_utime_ = -1;
  watching_ = false;
  backing_ = false;  // its start time is on the old clock
}

double MotionController::corner_turn(std::size_t i) const {
  if (i == 0 || i + 1 >= path_.size()) return 0.0;
  const double a = std::atan2(path_[i].y - path_[i - 1].y, path_[i].x - path_[i - 1].x);
  const double b = std::atan2(path_[i + 1].y - path_[i].y, path_[i + 1].x - path_[i].x);
  return std::fabs(angle_diff(b, a));
}

Pose2D MotionController::predicted_pose(int64_t now) const {
  Pose2D p = pose_.pose;
  if (p_.max_prediction_s <= 0.0) return p;
  const int64_t end = std::min<int64_t>(now, pose_.utime + static_cast<int64_t>(p_.max_prediction_s * 1e6));
  // Each command held from its utime until the next one's.
  for (std::size_t i = 0; i < history_.size(); ++i) {
    const int64_t t0 = std::max(history_[i].utime, pose_.utime);
    const int64_t t1 = std::min(i + 1 < history_.size() ? history_[i + 1].utime : end, end);
    if (t1 > t0) p = unicycle_step(p, history_[i].v, history_[i].w, (t1 - t0) * 1e-6);
  }
  return p;
}

void MotionController::advance_progress(const Pose2D& pose) {
  // Search forward (never back) within a window of path length, and never past an unpassed sharp corner.
  const double window_m = 2.0 * p_.lookahead_max_m + 0.5;
  double best_d = 1e18, ahead = 0.0;
  std::size_t best_seg = seg_;
  double best_t = along_;
  for (std::size_t i = seg_; i + 1 < path_.size(); ++i) {
    double t = 0.0;
    const double d = project(pose, path_[i], path_[i + 1], &t);
    if (i == seg_) t = std::max(t, along_);
    if (d < best_d - 1e-9) {
      best_d = d;
      best_seg = i;
      best_t = t;
    }
    ahead += (i == seg_ ? 1.0 - along_ : 1.0) * distance(path_[i], path_[i + 1]);
    if (ahead > window_m) break;
    if (i + 1 > passed_vertex_ && corner_turn(i + 1) > p_.sharp_corner_rad) break;
  }
  seg_ = best_seg;
  along_ = best_t;
}

double MotionController::remaining_from_progress(const Pose2D& pose) const {
  double rem = (1.0 - along_) * distance(path_[seg_], path_[seg_ + 1]);
  for (std::size_t i = seg_ + 1; i + 1 < path_.size(); ++i) rem += distance(path_[i], path_[i + 1]);
  return std::max(rem, distance(pose, path_.back()));
}

Pose2D MotionController::carrot(const Pose2D& pose, double lookahead, double* dist_to_hold, double* hold_turn) const {
  (void)pose;
  *dist_to_hold = -1.0;
  *hold_turn = 0.0;
  const Pose2D& a0 = path_[seg_];
  const Pose2D& b0 = path_[seg_ + 1];
  Pose2D from{a0.x + along_ * (b0.x - a0.x), a0.y + along_ * (b0.y - a0.y), 0.0};
  double left = lookahead, walked = 0.0;
  for (std::size_t i = seg_; i + 1 < path_.size(); ++i) {
    const Pose2D& b = path_[i + 1];
    const double len = distance(from, b);
    const bool hold = i + 1 > passed_vertex_ && corner_turn(i + 1) > p_.sharp_corner_rad;
    if (len > left) {
      const double t = len > 0.0 ? left / len : 0.0;
      return {from.x + t * (b.x - from.x), from.y + t * (b.y - from.y), 0.0};
    }
    walked += len;
    if (hold) {
      *dist_to_hold = walked;
      *hold_turn = corner_turn(i + 1);
      return b;
    }
    left -= len;
    from = b;
  }
  return path_.back();
}

ControllerOutput MotionController::limited(int64_t now, double dt, double v, double w, double decel,
                                           ControllerOutput out, double kappa, double v_min) {
  v = clampd(v, v_min, p_.max_v);
  const double dv = v < v_ ? decel * dt : p_.max_accel * dt;
  v_ = approach(v_, v, dv);
  // Following an arc, the turn rate comes from the speed actually commanded, so the arc stays the same.
  if (std::isfinite(kappa)) w = v_ * kappa;
  w = clampd(w, -p_.max_w, p_.max_w);
  w_ = approach(w_, w, p_.max_ang_accel * dt);
  out.v = v_;
  out.w = w_;
  history_.push_back({now, v_, w_});
  const int64_t keep = static_cast<int64_t>((p_.max_prediction_s + p_.pose_timeout_s + 1.0) * 1e6);
  while (!history_.empty() && history_.front().utime < now - keep) history_.pop_front();
  return out;
}

bool MotionController::check_blocked(int64_t now) {
  if (p_.blocked_time_s <= 0.0) return false;
  if (v_ < p_.blocked_min_v) {  // not pushing: nothing to judge
    watching_ = false;
    return false;
  }
  if (!watching_ || distance(pose_.pose, watch_pose_) > p_.blocked_distance_m) {
    watching_ = true;
    watch_pose_ = pose_.pose;
    watch_utime_ = now;
    return false;
  }
  if ((now - watch_utime_) * 1e-6 < p_.blocked_time_s) return false;
  watching_ = false;
  backing_ = true;
  backoff_pose_ = pose_.pose;
  backoff_utime_ = now;
  ++backoffs_;
  return true;
}

ControllerOutput MotionController::step(int64_t now) {
  const double dt = last_step_utime_ < 0 ? 0.0 : clampd((now - last_step_utime_) * 1e-6, 0.0, p_.max_dt_s);
  last_step_utime_ = now;
  ControllerOutput out;
  if (path_.empty()) {
    out.mode = ControllerMode::kIdle;
    return limited(now, dt, 0.0, 0.0, p_.stop_decel, out);
  }
  if (!has_pose_ || (now - pose_.utime) * 1e-6 > p_.pose_timeout_s) {
    out.mode = ControllerMode::kStalePose;
    return limited(now, dt, 0.0, 0.0, p_.stop_decel, out);
  }
  const Pose2D pose = predicted_pose(now);
  out.pose_used = pose;
  if (backing_) {
    const bool done = distance(pose_.pose, backoff_pose_) >= p_.backoff_distance_m ||
                      (now - backoff_utime_) * 1e-6 >= p_.backoff_timeout_s;
    if (!done) {
      out.mode = ControllerMode::kBackingOff;
      return limited(now, dt, -p_.backoff_speed, 0.0, p_.max_decel, out, std::numeric_limits<double>::quiet_NaN(),
                     -p_.backoff_speed);
    }
    backing_ = false;
    turning_ = true;  // face the path again before driving on
  }
  advance_progress(pose);
  // Sharp corners the robot has come close to are passed.
  for (std::size_t i = passed_vertex_ + 1; i + 1 < path_.size() && i <= seg_ + 1; ++i) {
    if (corner_turn(i) > p_.sharp_corner_rad) {
      if (distance(pose, path_[i]) <= p_.corner_pass_m || i <= seg_) passed_vertex_ = i;
      else break;
    }
  }
  const Pose2D& goal = path_.back();
  const double to_goal = distance(pose, goal);
  out.distance_to_goal_m = remaining_from_progress(pose);
  if (reached_ && to_goal > p_.rearm_m) reached_ = false;
  const bool on_last = seg_ + 2 >= path_.size();
  if (!reached_ && to_goal <= p_.goal_tolerance_m && (on_last || out.distance_to_goal_m <= p_.goal_tolerance_m)) {
    reached_ = true;
  }
  if (reached_) {
    const double err = angle_diff(goal.theta, pose.theta);
    if (p_.final_heading_tolerance_rad > 0.0 && std::fabs(err) > p_.final_heading_tolerance_rad) {
      out.mode = ControllerMode::kAligning;
      return limited(now, dt, 0.0, p_.heading_gain * err, p_.max_decel, out);
    }
    out.mode = ControllerMode::kReached;
    return limited(now, dt, 0.0, 0.0, p_.max_decel, out);
  }

  const double lookahead = clampd(p_.lookahead_min_m + p_.lookahead_time_s * v_, p_.lookahead_min_m, p_.lookahead_max_m);
  double dist_to_hold = -1.0, hold_turn = 0.0;
  const Pose2D c = carrot(pose, lookahead, &dist_to_hold, &hold_turn);
  out.carrot = c;
  const double dx = c.x - pose.x, dy = c.y - pose.y;
  const double ld = std::hypot(dx, dy);
  const double alpha = ld > 1e-6 ? angle_diff(std::atan2(dy, dx), pose.theta) : 0.0;
  if (std::fabs(alpha) > p_.turn_in_place_rad) turning_ = true;
  if (turning_ && std::fabs(alpha) < p_.turn_resume_rad) turning_ = false;
  if (turning_) {
    watching_ = false;
    out.mode = ControllerMode::kTurning;
    return limited(now, dt, 0.0, p_.heading_gain * alpha, p_.max_decel, out);
  }

  // Pure pursuit: the arc through the carrot has curvature 2 sin(alpha) / ld.
  const double kappa = ld > 1e-6 ? 2.0 * std::sin(alpha) / ld : 0.0;
  double v = p_.max_v;
  v = std::min(v, std::sqrt(2.0 * p_.approach_decel * std::max(0.0, out.distance_to_goal_m - 0.5 * p_.goal_tolerance_m)));
  if (dist_to_hold >= 0.0) {
    const double v_end = hold_turn > p_.turn_in_place_rad ? 0.0 : p_.corner_speed;
    v = std::min(v, std::sqrt(v_end * v_end + 2.0 * p_.approach_decel * std::max(0.0, dist_to_hold - 0.5 * p_.corner_pass_m)));
  }
  // Slow while the heading is off, so the lookahead stays short and the arc back to the path is tight.
  v = std::min(v, p_.max_v * std::max(0.0, 1.0 - std::fabs(alpha) / p_.turn_in_place_rad));
  if (std::fabs(kappa) > 1e-9) v = std::min(v, p_.max_w / std::fabs(kappa));
  v = std::max(v, p_.min_v);
  if (check_blocked(now)) {
    out.mode = ControllerMode::kBackingOff;
    return limited(now, dt, -p_.backoff_speed, 0.0, p_.stop_decel, out, std::numeric_limits<double>::quiet_NaN(),
                   -p_.backoff_speed);
  }
  out.mode = ControllerMode::kDriving;
  return limited(now, dt, v, 0.0, p_.max_decel, out, kappa);
}

}  // namespace botlab
