#pragma once
// The Mbot's path follower as a plain library: pure pursuit (carrot following, Coulter 1992) over a list of
// poses with speed and acceleration limits. It turns in place only when the heading error demands it, holds
// the carrot at sharp corners (so they are not cut into the obstacle the path bends around), slows for
// corners and for the goal on a constant-deceleration profile, and stops within a goal tolerance.
// It stops (decelerating at stop_decel) with no path or when the pose is stale: a pose's age is measured
// from its own utime, not its arrival time (slow links delay poses), and the pose is carried forward to
// the present along the commands sent since (latency compensation), up to max_prediction_s.
// No clock, no LCM: motion_controller_main.cpp adapts it to CONTROLLER_PATH / SLAM_POSE / MBOT_MOTOR_COMMAND.
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include "common/param_schema.hpp"
#include "common/pose.hpp"

namespace botlab {

struct ControllerParams {
  double max_v = 0.40;             // m/s, forward speed limit (the Mbot tops out near 0.5-0.8)
  double max_w = 2.5;              // rad/s, turn rate limit
  double max_accel = 0.8;          // m/s^2, speed-up limit
  double max_decel = 1.0;          // m/s^2, slow-down limit while following
  double max_ang_accel = 6.0;      // rad/s^2
  double stop_decel = 2.0;         // m/s^2, braking when the path is gone or the pose is stale
  // Speed profiles: v <= sqrt(v_end^2 + 2 * approach_decel * d) before the goal (v_end = 0) and before a
  // held corner (v_end = corner_speed, or 0 when the robot will turn in place there).
  double approach_decel = 0.5;     // m/s^2 (gentler than max_decel: precise stops)
  double corner_speed = 0.12;      // m/s through a held corner that is turned while moving
  double min_v = 0.03;             // m/s creep speed so the last centimetres are covered
  // Lookahead: L = clamp(lookahead_min_m + lookahead_time_s * v, lookahead_min_m, lookahead_max_m).
  double lookahead_min_m = 0.15;
  double lookahead_time_s = 0.5;
  double lookahead_max_m = 0.40;
  // A path vertex turning more than this is a sharp corner: the carrot waits at it until the robot is
  // within corner_pass_m of it, so the corner is not cut.
  double sharp_corner_rad = 0.6;
  double corner_pass_m = 0.04;
  // Heading error to the carrot above turn_in_place_rad: rotate in place (v = 0) until below turn_resume_rad.
  double turn_in_place_rad = 0.9;
  double turn_resume_rad = 0.15;
  double heading_gain = 3.0;       // rad/s per rad of heading error when turning in place / aligning
  // Goal: reached within goal_tolerance_m (then v = 0; re-engaged if the pose drifts beyond rearm_m).
  // With final_heading_tolerance_rad > 0 the robot then turns to the last pose's heading.
  double goal_tolerance_m = 0.02;
  double rearm_m = 0.08;
  double final_heading_tolerance_rad = -1.0;
  // Stale pose: older than pose_timeout_s (by its own utime) means stop.
  double pose_timeout_s = 1.0;
  double max_prediction_s = 0.5;   // latency compensation horizon (0 = off)
  // The time a pose holds for is its utime plus this. SLAM_POSE carries its scan's utime (the scan's start)
  // but estimates the pose at the scan's end: one scan period later (0.2 s at 5 Hz). 0 for TRUE_POSE.
  double pose_time_offset_s = 0.0;
  // Contact: commanding at least blocked_min_v forward for blocked_time_s while the measured pose (not the
  // prediction, which moves with the commands) stays within blocked_distance_m means the robot is pushing
  // against something (the simulator stops a robot at a wall; a real one spins its wheels). It then backs
  // off straight at backoff_speed until it has moved backoff_distance_m or backoff_timeout_s passed, and
  // resumes the path turning in place toward it. blocked_time_s <= 0 disables this.
  double blocked_time_s = 1.0;
  double blocked_min_v = 0.05;
  double blocked_distance_m = 0.02;
  double backoff_speed = 0.08;
  double backoff_distance_m = 0.12;
  double backoff_timeout_s = 3.0;
  // The command changes by the acceleration limits times the time since the previous step (the first step
  // keeps the command at rest); longer gaps between steps count as max_dt_s.
  double max_dt_s = 0.2;
};
// Every field by name with its doc and valid range (motion_controller's configuration file: config_file.hpp).
ParamSchema controller_param_schema(ControllerParams* p);

enum class ControllerMode : uint8_t {
  kIdle,        // no path
  kStalePose,   // no pose, or too old
  kDriving,     // pure pursuit
  kTurning,     // turning in place toward the carrot
  kAligning,    // at the goal position, turning to the final heading
  kReached,     // at the goal
  kBackingOff,  // blocked (pushing against an obstacle): reversing away from it
};
const char* to_string(ControllerMode m);

struct ControllerOutput {
  double v = 0.0;                  // m/s
  double w = 0.0;                  // rad/s
  ControllerMode mode = ControllerMode::kIdle;
  double distance_to_goal_m = 0.0; // along the path
  Pose2D pose_used;                // the (predicted) pose the command was computed from
  Pose2D carrot;
};

class MotionController {
 public:
  explicit MotionController(const ControllerParams& params = {});

  // A new path replaces the old one (an empty path stops the robot). One pose: drive to it.
  void set_path(const std::vector<Pose2D>& path);
  void clear_path() { set_path({}); }
  // The latest pose estimate, with the utime it holds for (SLAM_POSE carries its scan's utime).
  void set_pose(const TimedPose& pose);
  // One control step at time now_utime (the caller's clock, the same clock as the poses').
  ControllerOutput step(int64_t now_utime);
  // The poses' clock restarted elsewhere in time (a restarted simulator, a rebooted robot;
  // common/stream_clock.hpp): the pose and the command history on the old clock are forgotten, so the
  // first pose on the new clock is taken (not ignored as older) and nothing is carried across.
  void restart_clock();

  bool has_path() const { return !path_.empty(); }
  int backoffs() const { return backoffs_; }  // contacts detected (back-offs started) so far
  bool reached() const { return reached_; }
  const std::vector<Pose2D>& path() const { return path_; }
  const ControllerParams& params() const { return p_; }

 private:
  struct Command {
    int64_t utime;
    double v, w;
  };
  Pose2D predicted_pose(int64_t now_utime) const;
  void advance_progress(const Pose2D& pose);
  double remaining_from_progress(const Pose2D& pose) const;
  Pose2D carrot(const Pose2D& pose, double lookahead, double* dist_to_hold, double* hold_turn) const;
  double corner_turn(std::size_t vertex) const;
  // Applies the speed and acceleration limits and records the command. With a finite kappa, w = v * kappa.
  ControllerOutput limited(int64_t now, double dt, double v, double w, double decel, ControllerOutput out,
                           double kappa = std::numeric_limits<double>::quiet_NaN(), double v_min = 0.0);
  // Contact detection while driving (see ControllerParams::blocked_time_s); true when a back-off starts.
  bool check_blocked(int64_t now);

  ControllerParams p_;
  std::vector<Pose2D> path_;
  std::size_t seg_ = 0;            // the segment the robot is on (path_[seg_] -> path_[seg_ + 1])
  double along_ = 0.0;             // fraction along it
  std::size_t passed_vertex_ = 0;  // sharp corners at or before this vertex have been passed
  bool reached_ = false;
  bool turning_ = false;
  bool has_pose_ = false;
  TimedPose pose_;
  int64_t last_step_utime_ = -1;
  double v_ = 0.0, w_ = 0.0;       // the last command
  std::deque<Command> history_;    // recent commands, for latency compensation
  bool watching_ = false;          // contact detection: measured pose and time when driving started/moved
  Pose2D watch_pose_;
  int64_t watch_utime_ = 0;
  bool backing_ = false;           // backing off after a contact, from backoff_pose_ since backoff_utime_
  Pose2D backoff_pose_;
  int64_t backoff_utime_ = 0;
  int backoffs_ = 0;
};

// The pose after driving (v, w) for dt seconds from p along the exact arc (straight when w ~ 0).
Pose2D unicycle_step(const Pose2D& p, double v, double w, double dt);

}  // namespace botlab
