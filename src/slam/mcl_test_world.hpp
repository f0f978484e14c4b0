#pragma once
// A tiny simulator for the localization tests and benchmark (test code only): a room of axis-aligned
// boxes, its rasterised occupancy grid, a robot driving a smooth loop, exact ray-cast scans from the
// robot's pose at each beam's time (a moving, spinning lidar) and odometry with scale and random errors.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/laser_scan.hpp"
#include "common/pose.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab::mcltest {

struct Box {
  double x0, y0, x1, y1;
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

// A 9 m x 9 m room (walls 10 cm thick) in a 10 m x 10 m map, with asymmetric obstacles.
inline std::vector<Box> room() {
  return {{-4.6, -4.6, 4.6, -4.5}, {-4.6, 4.5, 4.6, 4.6}, {-4.6, -4.6, -4.5, 4.6}, {4.5, -4.6, 4.6, 4.6},
          {-0.5, -0.3, 0.6, 0.4},  {2.5, 2.0, 3.2, 3.5},  {-3.5, 2.5, -2.0, 2.8}, {-3.0, -3.6, -2.6, -1.5},
          {1.5, -3.5, 3.6, -3.2},  {3.0, -1.0, 3.3, 0.2}};
}

// The map: occupied where a cell centre lies in a box, free inside the room, unknown outside.
inline OccupancyGrid room_map(const std::vector<Box>& boxes, double res = 0.05) {
  OccupancyGrid g = OccupancyGrid::centered(10.0, 10.0, res);
  const GridGeometry& geo = g.geometry();
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const double wx = geo.cell_center_x(x), wy = geo.cell_center_y(y);
      bool occ = false;
      for (const Box& b : boxes) occ = occ || b.contains(wx, wy);
      const bool inside = std::fabs(wx) < 4.55 && std::fabs(wy) < 4.55;
      g(x, y) = occ ? 100 : (inside ? -100 : 0);
    }
  return g;
}

// Distance along a ray to the first box (slab method), or infinity.
inline double cast(const std::vector<Box>& boxes, double x, double y, double dx, double dy) {
  double best = std::numeric_limits<double>::infinity();
  for (const Box& b : boxes) {
    double t0 = 0.0, t1 = best;
    const double o[2] = {x, y}, d[2] = {dx, dy}, lo[2] = {b.x0, b.y0}, hi[2] = {b.x1, b.y1};
    bool hit = true;
    for (int a = 0; a < 2 && hit; ++a) {
      if (std::fabs(d[a]) < 1e-12) {
        hit = o[a] >= lo[a] && o[a] <= hi[a];
        continue;
      }
      double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      hit = t0 <= t1;
    }
    if (hit && t0 > 0.0) best = std::min(best, t0);
  }
  return best;
}

// The robot's true pose over time: a loop around the centre obstacle at about 0.25 m/s.
inline Pose2D truth_at(double t) {
  const double w = 0.1;  // rad/s around the loop
  const double ax = 2.2, ay = 1.6;
  const double x = ax * std::cos(w * t), y = ay * std::sin(w * t);
  const double vx = -ax * w * std::sin(w * t), vy = ay * w * std::cos(w * t);
  return {x, y, std::atan2(vy, vx)};
}

struct ScanSimParams {
  int beams = 300;
  double period_s = 0.2;
  double range_noise_m = 0.01;
  double dropout = 0.02;  // share of beams with no return
  double max_range_m = 12.0;
};

// One revolution starting at t0: beam i from the robot's true pose at its own time (clockwise thetas).
template <class TruthFn>
LaserScan simulate_scan(const std::vector<Box>& boxes, TruthFn truth, double t0, const ScanSimParams& p,
                        std::mt19937& rng) {
  LaserScan s;
  s.utime = static_cast<int64_t>(t0 * 1e6);
  std::normal_distribution<double> noise(0.0, p.range_noise_m);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < p.beams; ++i) {
    const double t = t0 + p.period_s * i / (p.beams - 1);
    const Pose2D x = truth(t);
    const float theta = static_cast<float>(2.0 * kPi * i / p.beams);
    const double dir = x.theta - theta;
    double r = cast(boxes, x.x, x.y, std::cos(dir), std::sin(dir));
    r = (r > p.max_range_m || u(rng) < p.dropout) ? 0.0 : r + noise(rng);
    s.ranges.push_back(static_cast<float>(r));
    s.thetas.push_back(theta);
    s.times.push_back(static_cast<int64_t>(t * 1e6));
  }
  return s;
}

// Odometry: integrates the true motion in small steps with a scale error and random noise, in its own
// frame starting at (0, 0, 0).
class Odometry {
 public:
  Odometry(uint32_t seed, double trans_scale = 1.02, double rot_scale = 0.98, double noise = 0.02)
      : rng_(seed), trans_scale_(trans_scale), rot_scale_(rot_scale), noise_(noise) {}
  template <class TruthFn>
  Pose2D at(TruthFn truth, double t) {
    const double dt = 0.01;
    if (!started_) last_truth_ = truth(0.0), t_ = 0.0, started_ = true;
    std::normal_distribution<double> n(0.0, 1.0);
    while (t_ + dt <= t + 1e-9) {
      t_ += dt;
      const Pose2D next = truth(t_);
      const Pose2D d = relative(last_truth_, next);
      const double trans = std::hypot(d.x, d.y) * trans_scale_ * (1.0 + noise_ * n(rng_));
      const double dir = std::atan2(d.y, d.x);
      const double rot = d.theta * rot_scale_ + noise_ * 0.05 * trans * n(rng_);
      odom_ = compose(odom_, {trans * std::cos(dir), trans * std::sin(dir), rot});
      last_truth_ = next;
    }
    return odom_;
  }

 private:
  std::mt19937 rng_;
  double trans_scale_, rot_scale_, noise_;
  bool started_ = false;
  double t_ = 0.0;
  Pose2D last_truth_, odom_;
};

}  // namespace botlab::mcltest
