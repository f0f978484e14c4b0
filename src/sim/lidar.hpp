#pragma once
// A spinning 2D lidar like the Mbot's RPLidar A1. Beam i of a revolution is taken at its own time
// times[i] (evenly spread over the revolution) from the TRUE pose at that time, so a scan taken while
// the robot moves or turns is skewed exactly as a real one is. thetas[i] grow clockwise (botlab: the
// beam points along pose.theta - thetas[i]). Each range gets Gaussian noise whose sigma grows with the
// range (Probabilistic Robotics 6.3, the p_hit term of the beam model), a beam fails to return with a
// small probability (p_max / p_rand), and anything beyond max_range or under min_range is no return (0).
// The scan's utime is the time of its last beam (the scan's end), which is also the utime of the
// pose estimated from it (docs/design.md section 3).
#include <cstdint>
#include <random>
#include <vector>

#include "common/laser_scan.hpp"
#include "common/pose.hpp"
#include "sim/world.hpp"

namespace botlab {

struct LidarParams {
  double scan_rate_hz = 5.0;          // revolutions per second
  int beams_per_rev = 300;            // beams per revolution
  double max_range = 12.0;            // m; farther walls give no return
  double min_range = 0.15;            // m; shorter ranges are inside the robot: no return
  double range_sigma = 0.01;          // m, noise at zero range
  double range_sigma_per_m = 0.005;   // m of sigma per m of range (about 1% at 2 m, like an RPLidar A1)
  double dropout_probability = 0.02;  // chance that a beam returns nothing (range 0)
  double theta_offset = 0.0;          // rad, clockwise angle of beam 0
};

struct SimScan {
  LaserScan scan;        // utime = times.back(), the scan's end
  TimedPose true_start;  // true pose at the first beam
  TimedPose true_end;    // true pose at the last beam (SLAM_POSE in the shipped logs)
};

class SpinningLidar {
 public:
  // Scans start at first_utime; beam j of revolution k is at first_utime + (k * N + j) * period / N.
  SpinningLidar(const LidarParams& params, int64_t first_utime, uint32_t seed);

  // Takes the beams whose times lie in (a.utime, b.utime], each from the pose interpolated between a
  // and b at its time. Completed scans are appended to `out`.
  void advance(const TimedPose& a, const TimedPose& b, const World& world, std::vector<SimScan>* out);

  const LidarParams& params() const { return p_; }
  int64_t next_beam_utime() const { return beam_utime(next_beam_); }

 private:
  int64_t beam_utime(int64_t beam) const;
  float measure(const Pose2D& pose, int i, const World& world);

  LidarParams p_;
  int64_t first_utime_;
  int64_t period_us_;
  int64_t next_beam_ = 0;         // global beam counter (revolution * N + index)
  std::vector<double> cos_, sin_;  // clockwise beam angle table, by index
  SimScan current_;
  std::mt19937 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace botlab
