#pragma once
// CARMEN text logs (one message a line): the parsing of the lines the importer uses, as plain values.
//   ODOM x y theta tv rv accel timestamp hostname logger_timestamp
//   FLASER n r1 .. rn x y theta odom_x odom_y odom_theta timestamp hostname logger_timestamp
//   ROBOTLASER1 laser_type start_angle fov angular_resolution max_range accuracy remission_mode
//               n r1 .. rn m e1 .. em laser_x laser_y laser_theta robot_x robot_y robot_theta
//               tv rv forward_safety_dist side_safety_dist turn_axis timestamp hostname logger_timestamp
// Angles in CARMEN are counter-clockwise, radians; the laser's beam i points at start + i * resolution.
#include <string>
#include <vector>

#include "common/pose.hpp"

namespace botlab {

struct CarmenOdom {
  double time = 0.0;   // seconds (the message's timestamp)
  Pose2D pose;
};

struct CarmenLaser {
  double time = 0.0;
  std::vector<float> ranges;        // metres, as logged
  std::vector<float> remissions;    // ROBOTLASER1 only (may be empty)
  double start_angle = 0.0;         // counter-clockwise angle of beam 0, radians
  double angular_resolution = 0.0;  // counter-clockwise step between beams, radians
  double max_range = 0.0;           // 0 when the line does not say (FLASER)
  Pose2D laser_pose;                // corrected / logged pose of the laser
  Pose2D odom_pose;                 // odometry (FLASER) or robot pose (ROBOTLASER1) at the same time
};

enum class CarmenLineKind {
  kOdom,
  kLaser,     // FLASER or ROBOTLASER1
  kIgnored,   // a known CARMEN message or comment the importer does not use (PARAM, SYNC, NEFF, ...)
  kUnknown,   // not a CARMEN message name
  kBad,       // a used message that is short or holds a non-number; see the error
};

struct CarmenLine {
  CarmenLineKind kind = CarmenLineKind::kIgnored;
  std::string name;      // the first word ("FLASER", "ODOM", ...)
  CarmenOdom odom;
  CarmenLaser laser;
  std::string error;     // for kBad: which field is wrong
};

struct CarmenParseParams {
  // FLASER lines do not give their angles: beam i of n points at flaser_start + i * flaser_fov / n
  // (a SICK's 180 one-degree beams from -90 to +89 degrees).
  double flaser_fov_rad = kPi;
  double flaser_start_rad = -kPi / 2;
};

// Parses one line (without its newline). Never throws.
CarmenLine parse_carmen_line(const std::string& line, const CarmenParseParams& params = {});

}  // namespace botlab
