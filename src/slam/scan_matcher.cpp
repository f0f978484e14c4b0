#include "slam/scan_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "slam/distance_field.hpp"

namespace botlab {

void scan_end_points(const std::vector<ScanRay>& rays, float min_range_m, float max_range_m, int stride,
                     std::vector<Point2f>* out) {
  out->clear();
  const int step = std::max(1, stride);
  for (std::size_t i = 0; i < rays.size(); i += step) {
    const ScanRay& r = rays[i];
    if (!r.hit() || r.range < min_range_m || r.range > max_range_m) continue;
    out->push_back({r.origin_x + r.range * r.cos_dir, r.origin_y + r.range * r.sin_dir});
  }
}

MatchGrid MatchGrid::from_points(const std::vector<Point2f>& points, const MatchGridParams& params) {
  MatchGrid g;
  if (points.empty()) return g;
  float x0 = points[0].x, x1 = x0, y0 = points[0].y, y1 = y0;
  for (const auto& p : points) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  GridGeometry geo;
  geo.meters_per_cell = params.meters_per_cell;
  geo.origin_x = std::floor((x0 - params.margin_m) / params.meters_per_cell) * params.meters_per_cell;
  geo.origin_y = std::floor((y0 - params.margin_m) / params.meters_per_cell) * params.meters_per_cell;
  geo.width = static_cast<int>(std::ceil((x1 + params.margin_m - geo.origin_x) / params.meters_per_cell)) + 1;
  geo.height = static_cast<int>(std::ceil((y1 + params.margin_m - geo.origin_y) / params.meters_per_cell)) + 1;
  OccupancyGrid occ(geo, -1);
  for (const auto& p : points) {
    const CellIndex c = geo.world_to_cell(p.x, p.y);
    if (geo.contains(c)) occ(c.x, c.y) = 1;
  }
  g.build(occ, params);
  return g;
}

MatchGrid MatchGrid::from_grid(const OccupancyGrid& grid, const MatchGridParams& params) {
  MatchGrid g;
  g.build(grid, params);
  return g;
}

void MatchGrid::build(const OccupancyGrid& occ, const MatchGridParams& params) {
  DistanceFieldParams dp;
  dp.max_distance_m = params.max_distance_m;
  const DistanceField df(occ, dp);
  geo_ = occ.geometry();
  max_distance_ = params.max_distance_m;
  dist_ = df.values();
  like_.resize(dist_.size());
  const float inv = 1.0f / (2.0f * params.sigma_m * params.sigma_m);
  for (std::size_t i = 0; i < dist_.size(); ++i) like_[i] = std::exp(-dist_[i] * dist_[i] * inv);
}

float MatchGrid::distance(double wx, double wy, double* gx, double* gy) const {
  // Distances are sampled at cell centres: shift by half a cell for bilinear interpolation.
  const double u = geo_.world_to_grid_x(wx) - 0.5, v = geo_.world_to_grid_y(wy) - 0.5;
  const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
  if (i < 0 || j < 0 || i + 1 >= geo_.width || j + 1 >= geo_.height) {
    *gx = *gy = 0;
    return max_distance_;
  }
  const double fx = u - i, fy = v - j;
  const std::size_t k = geo_.index(i, j);
  const double d00 = dist_[k], d10 = dist_[k + 1], d01 = dist_[k + geo_.width], d11 = dist_[k + geo_.width + 1];
  const double inv_res = 1.0 / geo_.meters_per_cell;
  *gx = ((d10 - d00) * (1 - fy) + (d11 - d01) * fy) * inv_res;
  *gy = ((d01 - d00) * (1 - fx) + (d11 - d10) * fx) * inv_res;
  return static_cast<float>((d00 * (1 - fx) + d10 * fx) * (1 - fy) + (d01 * (1 - fx) + d11 * fx) * fy);
}

double ScanMatcher::prior_factor(const Pose2D& pose, const Pose2D& guess) const {
  double e = 0;
  if (params_.prior_sigma_xy_m > 0) {
    const double dx = (pose.x - guess.x) / params_.prior_sigma_xy_m, dy = (pose.y - guess.y) / params_.prior_sigma_xy_m;
    e += dx * dx + dy * dy;
  }
  if (params_.prior_sigma_theta_rad > 0) {
    const double d = wrap_angle(pose.theta - guess.theta) / params_.prior_sigma_theta_rad;
    e += d * d;
  }
  return std::exp(-0.5 * e);
}

double ScanMatcher::score_at(const std::vector<Point2f>& points, const Pose2D& pose, const MatchGrid& grid) {
  if (points.empty() || grid.empty()) return 0.0;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const GridGeometry& g = grid.geometry();
  double sum = 0;
  for (const auto& p : points) {
    const CellIndex cell = g.world_to_cell(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y);
    sum += grid.likelihood_or_zero(cell.x, cell.y);
  }
  return sum / points.size();
}

ScanMatchResult ScanMatcher::match(const std::vector<Point2f>& points, const Pose2D& guess, const MatchGrid& grid) {
  ScanMatchResult res;
  res.pose = guess;
  res.points = static_cast<int>(points.size());
  if (points.empty() || grid.empty()) return res;
  const GridGeometry& g = grid.geometry();
  const double res_m = g.meters_per_cell;
  const int step = std::max(1, params_.xy_step_cells);
  const int nxy = static_cast<int>(std::floor(params_.window_xy_m / (res_m * step)));
  const int nth = params_.theta_step_rad > 0 ? static_cast<int>(std::floor(params_.window_theta_rad / params_.theta_step_rad)) : 0;
  const std::size_t np = points.size();
  // Per theta: each point's cell at the window centre (guess x, y), as integer cell coordinates.
  const std::size_t n_theta = 2 * nth + 1;
  cells_.resize(n_theta * np * 2);
  const double gu = g.world_to_grid_x(guess.x), gv = g.world_to_grid_y(guess.y);
  for (std::size_t t = 0; t < n_theta; ++t) {
    const double th = guess.theta + (static_cast<int>(t) - nth) * params_.theta_step_rad;
    const double c = std::cos(th), s = std::sin(th);
    int* row = &cells_[t * np * 2];
    for (std::size_t i = 0; i < np; ++i) {
      const double px = points[i].x, py = points[i].y;
      row[2 * i] = static_cast<int>(std::floor(gu + (c * px - s * py) / res_m));
      row[2 * i + 1] = static_cast<int>(std::floor(gv + (s * px + c * py) / res_m));
    }
  }
  // The prior is separable: exp(-dx^2/2s^2) exp(-dy^2/2s^2) exp(-dth^2/2s^2), one table per axis.
  prior_xy_.assign(2 * nxy + 1, 1.0);
  prior_theta_.assign(n_theta, 1.0);
  if (params_.prior_sigma_xy_m > 0)
    for (int i = -nxy; i <= nxy; ++i) {
      const double d = i * step * res_m / params_.prior_sigma_xy_m;
      prior_xy_[i + nxy] = std::exp(-0.5 * d * d);
    }
  if (params_.prior_sigma_theta_rad > 0)
    for (int t = -nth; t <= nth; ++t) {
      const double d = t * params_.theta_step_rad / params_.prior_sigma_theta_rad;
      prior_theta_[t + nth] = std::exp(-0.5 * d * d);
    }
  double best = -1;
  int best_t = nth, best_dx = 0, best_dy = 0;
  for (std::size_t t = 0; t < n_theta; ++t) {
    const int* row = &cells_[t * np * 2];
    for (int iy = -nxy; iy <= nxy; ++iy) {
      for (int ix = -nxy; ix <= nxy; ++ix) {
        const int dx = ix * step, dy = iy * step;
        double sum = 0;
        for (std::size_t i = 0; i < np; ++i) sum += grid.likelihood_or_zero(row[2 * i] + dx, row[2 * i + 1] + dy);
        sum *= prior_theta_[t] * prior_xy_[ix + nxy] * prior_xy_[iy + nxy];
        // Ties (flat score) prefer the candidate nearest the guess.
        const double pen = 1e-9 * (std::abs(ix) + std::abs(iy) + std::abs(static_cast<int>(t) - nth));
        if (sum - pen > best) best = sum - pen, best_t = static_cast<int>(t), best_dx = dx, best_dy = dy;
      }
    }
  }
  Pose2D found{guess.x + best_dx * res_m, guess.y + best_dy * res_m,
               wrap_angle(guess.theta + (best_t - nth) * params_.theta_step_rad)};
  res.search_score = score_at(points, found, grid);
  res.pose = found;
  if (params_.refine) {
    const Pose2D r = refine(points, found, grid);
    if (distance(r, found) <= params_.refine_max_shift_m) res.pose = r;
  }
  res.score = score_at(points, res.pose, grid);
  return res;
}

Pose2D ScanMatcher::refine(const std::vector<Point2f>& points, const Pose2D& start, const MatchGrid& grid) const {
  Pose2D p = start;
  const double maxd = params_.refine_max_distance_m;
  for (int it = 0; it < params_.refine_iterations; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    int used = 0;
    for (const auto& q : points) {
      const double wx = p.x + c * q.x - s * q.y, wy = p.y + s * q.x + c * q.y;
      double gx, gy;
      const double d = grid.distance(wx, wy, &gx, &gy);
      if (d > maxd) continue;
      // d(T p) with T = (x, y, theta): Jacobian [gx, gy, gx * dwx/dtheta + gy * dwy/dtheta].
      const Eigen::Vector3d J(gx, gy, gx * (-s * q.x - c * q.y) + gy * (c * q.x - s * q.y));
      H += J * J.transpose();
      b += J * d;
      ++used;
    }
    if (used < 3) break;
    H.diagonal() += Eigen::Vector3d(1e-6, 1e-6, 1e-6) * (1.0 + H.trace());
    const Eigen::Vector3d delta = -H.ldlt().solve(b);
    if (!delta.allFinite()) break;
    p = {p.x + delta(0), p.y + delta(1), wrap_angle(p.theta + delta(2))};
    if (std::hypot(delta(0), delta(1)) < 1e-5 && std::fabs(delta(2)) < 1e-5) break;
  }
  return p;
}

}  // namespace botlab
