#include "slam/moving_laser_scan.hpp"

#include <cmath>

namespace botlab {

void build_moving_scan(const LaserScan& scan, const Pose2D& start_pose, const Pose2D& end_pose,
                       const MovingScanParams& params, std::vector<ScanRay>* out) {
  out->clear();
  const std::size_t n = scan.size();
  if (n == 0) return;
  const int64_t t0 = scan.start_utime();
  const int64_t t1 = scan.end_utime();
  const double span = static_cast<double>(t1 - t0);
  // The start pose seen from the end pose; beam i's origin lies on the interpolation between this and identity.
  const Pose2D start_in_end = relative(end_pose, start_pose);
  const Pose2D identity{};
  const std::size_t stride = params.beam_stride > 0 ? static_cast<std::size_t>(params.beam_stride) : 1;
  out->reserve(n / stride + 1);
  for (std::size_t i = 0; i < n; i += stride) {
    const double alpha = span > 0.0 ? static_cast<double>(scan.times[i] - t0) / span : 1.0;
    const Pose2D o = interpolate(start_in_end, identity, alpha);
    // Botlab lidar convention: thetas grow clockwise, the beam points along pose.theta - theta.
    const double dir = o.theta - static_cast<double>(scan.thetas[i]);
    ScanRay r;
    r.origin_x = static_cast<float>(o.x);
    r.origin_y = static_cast<float>(o.y);
    r.cos_dir = static_cast<float>(std::cos(dir));
    r.sin_dir = static_cast<float>(std::sin(dir));
    r.range = scan.ranges[i];
    out->push_back(r);
  }
}

}  // namespace botlab
