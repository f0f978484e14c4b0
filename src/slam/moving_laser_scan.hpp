#pragma once
// THE moving laser scan, shared by mapping and localization. A spinning lidar takes a revolution
// (~0.2 s) while the robot moves, so each beam starts from the robot pose at that beam's own time.
// The beams are expressed in the frame of the robot's pose at the END of the scan: mapping places them
// with the estimated end pose, the sensor model with each particle's pose (one rigid transform per
// particle, no re-interpolation per particle). Only the relative motion from start to end is used.
#include <vector>

#include "common/laser_scan.hpp"
#include "common/pose.hpp"

namespace botlab {

struct ScanRay {
  float origin_x = 0, origin_y = 0;  // beam origin in the end-pose frame
  float cos_dir = 1, sin_dir = 0;    // beam direction in the end-pose frame
  float range = 0;                   // metres; 0 = no return
  bool hit() const { return range > 0.0f; }
};

struct MovingScanParams {
  int beam_stride = 1;  // use every n-th beam
};

// start_pose / end_pose: the robot at scan.start_utime() and scan.end_utime(), in any common frame.
// Appends nothing to `out` for skipped beams; `out` is cleared first and its capacity reused.
void build_moving_scan(const LaserScan& scan, const Pose2D& start_pose, const Pose2D& end_pose,
                       const MovingScanParams& params, std::vector<ScanRay>* out);

// A ray placed in the world by the end pose: origin and unit direction.
struct WorldRay {
  double x0, y0, dx, dy;
  float range;
};
inline WorldRay place_ray(const ScanRay& r, const Pose2D& end_pose) {
  const double c = std::cos(end_pose.theta), s = std::sin(end_pose.theta);
  return {end_pose.x + c * r.origin_x - s * r.origin_y, end_pose.y + s * r.origin_x + c * r.origin_y,
          c * r.cos_dir - s * r.sin_dir, s * r.cos_dir + c * r.sin_dir, r.range};
}

}  // namespace botlab
