#pragma once
// The relations metric of Kuemmerle et al., "On measuring the accuracy of SLAM algorithms"
// (Autonomous Robots, 2009): for each relation (t1, t2, true relative pose of the robot at t2 seen from
// t1), the error is the estimated relative pose composed with the inverse of the true one,
// e = true^-1 (+) (est_t1^-1 (+) est_t2); report mean and standard deviation of |e.translation| (m) and
// |e.rotation| (deg). Plain functions: parsing throws naming file:line, the metric takes values.
#include <cstdint>
#include <string>
#include <vector>

#include "common/pose.hpp"

namespace botlab {

struct Relation {
  int64_t t1 = 0, t2 = 0;  // utime (microseconds)
  Pose2D rel;              // true pose at t2 in the frame of the pose at t1
  int line = 0;            // line in the file it came from (0 if built in code)
};

// Reads a relations file: one relation a line, "t1 t2 x y z roll pitch yaw" (seconds, metres, radians;
// z, roll, pitch must be 0 for a 2D log but are only read). Blank lines and '#' comments are skipped.
// Throws std::runtime_error "path:line: ..." on the first bad line.
std::vector<Relation> read_relations(const std::string& path);
// The same from text (name is used in error messages).
std::vector<Relation> parse_relations(const std::string& text, const std::string& name);

struct RelationsErrorParams {
  // A relation stamp within this of a trajectory pose uses that pose as is (SLAM output carries the
  // scan's utime exactly; TUM text rounds to 1 us).
  int64_t exact_tolerance_us = 1000;
  // Otherwise the pose is interpolated (common/pose.hpp interpolate_at) between the two trajectory poses
  // around the stamp, if they are at most this far apart (raw Intel odometry comes at ~10 Hz, scans at
  // ~5 Hz, but in bursts with gaps of up to 3 s while the robot stands); stamps outside the trajectory or in a larger gap count as missing.
  int64_t max_interpolation_gap_us = 5000000;
};

struct RelationsError {
  int used = 0;           // relations scored
  int missing = 0;        // relations with a stamp the trajectory cannot answer
  int exact_stamps = 0;   // stamps answered by a pose within exact_tolerance_us
  int interpolated_stamps = 0;
  double trans_mean_m = 0, trans_std_m = 0, trans_max_m = 0;
  double rot_mean_deg = 0, rot_std_deg = 0, rot_max_deg = 0;
};

// The pose of a trajectory at t, exact or interpolated by the rules of params; false when missing.
// `traj` must be sorted by utime.
bool trajectory_pose_at(const std::vector<TimedPose>& traj, int64_t t, const RelationsErrorParams& params,
                        Pose2D* out, bool* exact);

// The metric. `traj` need not be sorted (it is sorted by utime internally).
RelationsError relations_error(std::vector<TimedPose> traj, const std::vector<Relation>& relations,
                               const RelationsErrorParams& params = {});

}  // namespace botlab
