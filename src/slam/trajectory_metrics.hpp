#pragma once
// Trajectory evaluation (DESIGN.md section 6), the same in every tool: the pose error at each estimate
// is the estimate against ground truth interpolated (interpolate_at) to the estimate's time, after
// aligning the start: the whole estimate is moved by the one rigid transform that puts its first pose
// (of those with truth) on the truth at that time. Position error in metres, heading error in radians.
// Reported as mean, RMSE and max (the absolute trajectory error, ATE, of Sturm et al. with the
// start alignment instead of a least-squares fit).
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

}  // namespace botlab
