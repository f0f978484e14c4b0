#pragma once
// Trajectory evaluation (docs/design.md section 7), the same in every tool: the pose error at each estimate
// is the estimate against ground truth interpolated (interpolate_at) to the estimate's time, after
// aligning the start: the whole estimate is moved by the one rigid transform that puts its first pose
// (of those with truth) on the truth at that time. Position error in metres, heading error in radians.
// Reported as mean, RMSE and max (the absolute trajectory error, ATE, of Sturm et al. with the
// start alignment instead of a least-squares fit; the least-squares fit, as `evo_ape -a` does, on
// request: TrajectoryErrorParams::best_fit).
//
// Clocks (estimate_time_offset, restamp_constant_rate): ground truth recorded on another machine can be
// stamped late (motion capture stamped when it reached the logger, after a network). The lag is
// measured from the motion alone, independently of any estimator: the yaw rate and the speed of a
// reference on the robot's clock (wheel odometry, the gyro) are cross-correlated with those of the
// truth read at t + offset, and the offset that agrees best is the lag.
#include <cstdint>
#include <vector>

#include "common/pose.hpp"

namespace botlab {

struct TrajectoryErrorParams {
  bool align_start = true;
  // The truth of the robot at time t is read at t + truth_time_offset_us (a positive offset: truth is
  // stamped late). 0 = as logged; tools report any other value next to the plain figure.
  int64_t truth_time_offset_us = 0;
  // An estimate is only scored when truth exists on both sides within this gap (no extrapolation).
  // 5 s: logs whose truth comes once per scan (CARMEN imports, one scan every ~3 s) still score;
  // a motion-capture stream (100 Hz) never has such gaps except where it dropped out.
  int64_t max_truth_gap_us = 5000000;
  // Instead of the start: the one rigid transform minimising the sum of squared position errors over
  // all matched poses (Umeyama 1991 without scale; `evo_ape -a`). A diagnostic: it hides a wrong
  // start heading, which start alignment charges to every later pose.
  bool best_fit = false;
};

struct PoseError {
  int64_t utime = 0;     // the estimate's time
  Pose2D estimate;       // after the alignment
  Pose2D truth;          // interpolated to utime (+ offset)
  double position_m = 0;
  double heading_rad = 0;  // absolute, wrapped
};

struct ErrorStats {
  int64_t count = 0;
  double mean_m = 0, rmse_m = 0, max_m = 0;
  double mean_heading_rad = 0, rmse_heading_rad = 0, max_heading_rad = 0;
};

struct TrajectoryErrors {
  std::vector<PoseError> per_pose;  // the estimates with truth, in time order
  int64_t unmatched = 0;            // estimates without truth around their time
  Pose2D alignment;                 // applied to the estimate: aligned = compose(alignment, estimate)
  ErrorStats stats;
};

// Truth interpolated at time t: false when t is outside the truth or in a gap longer than max_gap_us.
// `truth` sorted by time.
bool truth_at(const std::vector<TimedPose>& truth, int64_t t, int64_t max_gap_us, Pose2D* out);

// `estimate` and `truth` sorted by time (out-of-order poses are skipped).
TrajectoryErrors trajectory_errors(const std::vector<TimedPose>& estimate, const std::vector<TimedPose>& truth,
                                   const TrajectoryErrorParams& params = {});

ErrorStats error_stats(const std::vector<PoseError>& errors);

// The rigid transform T minimising sum |T(from_i) - to_i|^2 over the positions (Umeyama 1991, no
// scale, the 2-D closed form: the rotation is atan2 of the cross and dot sums of the centred points).
// Identity for fewer than 2 pairs.
Pose2D best_fit_alignment(const std::vector<Pose2D>& from, const std::vector<Pose2D>& to);

struct TimeOffsetParams {
  // The offsets searched (truth read at t + offset), seconds.
  double min_offset_s = -1.0;
  double max_offset_s = 2.0;
  double step_s = 0.005;
  // The rates are compared at reference times this far apart, each a central difference over
  // +- rate_half_window_s (0.1 s: smooths 100 Hz motion-capture jitter, keeps a 90-degree turn's shape).
  double sample_step_s = 0.01;
  double rate_half_window_s = 0.1;
  // Compare speeds too (false for a heading-only reference such as an integrated gyro).
  bool use_speed = true;
  // Only reference times when the reference moves (yaw rate or speed above these) are compared, so a
  // long stationary start does not dilute the correlation with noise.
  double min_yaw_rate_rad_s = 0.05;
  double min_speed_m_s = 0.02;
  int min_samples = 50;  // fewer comparable samples: no estimate
};

struct TimeOffsetEstimate {
  bool valid = false;
  double offset_s = 0.0;  // truth at t + offset_s agrees best with the reference at t
  // Pearson correlations of the rates at the best offset and at 0 (0 when not compared).
  double yaw_rate_correlation = 0.0, speed_correlation = 0.0;
  double yaw_rate_correlation_at_zero = 0.0, speed_correlation_at_zero = 0.0;
  int64_t samples = 0;
};

// The time offset between `reference` (the robot's clock: odometry, or a heading from the gyro) and
// `truth`: the offset maximising the sum of the correlations of yaw rate (and speed) over the times
// the reference moves. Both sorted by time. The correlation is insensitive to the odometry's scale
// error and to the frames differing by a rigid transform.
TimeOffsetEstimate estimate_time_offset(const std::vector<TimedPose>& reference, const std::vector<TimedPose>& truth,
                                        const TimeOffsetParams& params = {});

// The poses re-stamped at a constant rate: pose k at a + b k, the least-squares line through the logged
// stamps against the index (keeps the mean stamp and the average rate). For a stream produced at a
// fixed rate (motion capture) but stamped on arrival after a bursty link: the arrival jitter goes,
// a constant lag (estimate_time_offset) and any dropped frames stay. `poses` sorted by time.
std::vector<TimedPose> restamp_constant_rate(const std::vector<TimedPose>& poses, double* period_s = nullptr);

// A lag that drifts (a link whose delay changes): estimate_time_offset in windows of the reference,
// each searched within +- search_s of the whole log's lag, gives the lag at each window's centre
// (windows where the reference hardly moves are skipped); the truth is then re-stamped onto the
// reference's clock through the lag interpolated between the centres. A diagnostic of the truth's
// timing: it removes whatever along-track error a varying lag causes, so report it beside, never
// instead of, the constant-lag figures, and score the reference (odometry) on it too.
struct ClockDriftParams {
  double window_s = 3.0;   // two or three turns or straights of an Mbot square
  double spacing_s = 0.5;  // between window centres
  double search_s = 0.3;   // around the whole log's lag
  TimeOffsetParams offset;
};

struct ClockDrift {
  bool valid = false;
  std::vector<std::pair<int64_t, double>> lag_at;  // (reference time, lag in seconds) per window kept
  double min_lag_s = 0.0, max_lag_s = 0.0;
};

// The truth re-stamped onto the reference's clock (stamp s -> the reference time t with
// t + lag(t) = s); the lags found in *drift. Truth samples whose new stamps would not increase are
// dropped. Returns the truth unchanged (drift->valid false) when no window could be measured.
std::vector<TimedPose> follow_clock_drift(const std::vector<TimedPose>& reference, const std::vector<TimedPose>& truth,
                                          const ClockDriftParams& params = {}, ClockDrift* drift = nullptr);

}  // namespace botlab
