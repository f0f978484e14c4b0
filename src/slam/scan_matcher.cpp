#include "slam/scan_matcher.hpp"

#include <algorithm>
#include <cmath>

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
  std::vector<double> sums(geo.num_cells() * 6, 0.0);
  for (const auto& p : points) {
    const CellIndex c = geo.world_to_cell(p.x, p.y);
    if (!geo.contains(c)) continue;
    occ(c.x, c.y) = 1;
    // Moments relative to the cell centre (small numbers: no cancellation in the covariance).
    const double dx = p.x - geo.cell_center_x(c.x), dy = p.y - geo.cell_center_y(c.y);
    double* s = &sums[geo.index(c) * 6];
    s[0] += 1, s[1] += dx, s[2] += dy, s[3] += dx * dx, s[4] += dx * dy, s[5] += dy * dy;
  }
  g.build(occ, sums, params);
  return g;
}

MatchGrid MatchGrid::from_grid(const OccupancyGrid& grid, const MatchGridParams& params) {
  MatchGrid g;
  // Each obstacle cell is one point at its centre.
  std::vector<double> sums(grid.num_cells() * 6, 0.0);
  for (std::size_t i = 0; i < grid.num_cells(); ++i)
    if (grid.at_index(i) > 0) sums[i * 6] = 1;
  g.build(grid, sums, params);
  return g;
}

void MatchGrid::build(const OccupancyGrid& occ, const std::vector<double>& sums, const MatchGridParams& params) {
  geo_ = occ.geometry();
  max_distance_ = params.max_distance_m;
  // Surfels: the mean of each obstacle cell's points; the normal from the points of its 3 x 3 cells.
  const int w = geo_.width, h = geo_.height;
  const double res = geo_.meters_per_cell;
  surfels_.clear();
  nearest_.assign(geo_.num_cells(), -1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (occ(x, y) <= 0) continue;
      const double* s = &sums[geo_.index(x, y) * 6];
      if (s[0] <= 0) continue;
      Surfel sf;
      sf.mx = static_cast<float>(geo_.cell_center_x(x) + s[1] / s[0]);
      sf.my = static_cast<float>(geo_.cell_center_y(y) + s[2] / s[0]);
      // Moments of the 3 x 3 neighbourhood about this cell's centre.
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
      for (int j = -1; j <= 1; ++j) {
        for (int i = -1; i <= 1; ++i) {
          if (!geo_.contains(x + i, y + j) || occ(x + i, y + j) <= 0) continue;
          const double* t = &sums[geo_.index(x + i, y + j) * 6];
          if (t[0] <= 0) continue;
          const double ox = i * res, oy = j * res;  // that cell's centre relative to this one's
          n += t[0], sx += t[1] + t[0] * ox, sy += t[2] + t[0] * oy;
          sxx += t[3] + 2 * ox * t[1] + t[0] * ox * ox;
          sxy += t[4] + ox * t[2] + oy * t[1] + t[0] * ox * oy;
          syy += t[5] + 2 * oy * t[2] + t[0] * oy * oy;
        }
      }
      if (n >= 3) {
        const double mx = sx / n, my = sy / n;
        const double cxx = sxx / n - mx * mx, cxy = sxy / n - mx * my, cyy = syy / n - my * my;
        // Eigenvalues of the 2 x 2 covariance; a line when the small one is well below the large one.
        const double tr = cxx + cyy, det = cxx * cyy - cxy * cxy;
        const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
        const double lmax = 0.5 * tr + disc, lmin = 0.5 * tr - disc;
        // 0.1: spread along at least ~3x the spread across (chosen, not tuned).
        if (lmax > 0 && lmin < 0.1 * lmax) {
          // Normal: the eigenvector of lmin, orthogonal to the principal direction.
          const double a = 0.5 * std::atan2(2 * cxy, cxx - cyy);  // principal axis angle
          sf.nx = static_cast<float>(-std::sin(a)), sf.ny = static_cast<float>(std::cos(a));
          sf.line = true;
        }
      }
      nearest_[geo_.index(x, y)] = static_cast<int>(surfels_.size());
      surfels_.push_back(sf);
    }
  }
  // Each cell's nearest surfel: the distance field's nearest obstacle, with the surfel means as the sites.
  std::vector<float> site_xy(2 * geo_.num_cells(), 0.0f);
  for (std::size_t i = 0; i < nearest_.size(); ++i) {
    if (nearest_[i] < 0) continue;
    site_xy[2 * i] = surfels_[nearest_[i]].mx, site_xy[2 * i + 1] = surfels_[nearest_[i]].my;
  }
  const DistanceField df(occ, {.max_distance_m = params.max_distance_m, .nearest = true}, &site_xy);
  const std::vector<float>& dist = df.values();
  like_.resize(dist.size());
  inv_two_sigma2_ = 1.0f / (2.0f * params.sigma_m * params.sigma_m);
  for (std::size_t i = 0; i < dist.size(); ++i) like_[i] = std::exp(-dist[i] * dist[i] * inv_two_sigma2_);
  const std::vector<int> surfel_of_cell = std::move(nearest_);
  nearest_.assign(geo_.num_cells(), -1);
  for (std::size_t i = 0; i < nearest_.size(); ++i) {
    const int cell = df.nearest_obstacle(i);
    if (cell >= 0) nearest_[i] = surfel_of_cell[cell];
  }
}

const MatchGrid::Surfel* MatchGrid::nearest_surfel(double wx, double wy) const {
  const CellIndex c = geo_.world_to_cell(wx, wy);
  if (!geo_.contains(c)) return nullptr;
  const int k = nearest_[geo_.index(c)];
  return k < 0 ? nullptr : &surfels_[k];
}

float MatchGrid::likelihood(double wx, double wy) const {
  const Surfel* sf = nearest_surfel(wx, wy);
  if (sf == nullptr) return 0.0f;
  const double ex = wx - sf->mx, ey = wy - sf->my;
  double d2 = ex * ex + ey * ey;
  if (sf->line) {
    const double across = sf->nx * ex + sf->ny * ey;
    const double along = std::max(0.0, std::fabs(sf->nx * ey - sf->ny * ex) - 0.5 * geo_.meters_per_cell);
    d2 = across * across + along * along;
  }
  if (d2 > static_cast<double>(max_distance_) * max_distance_) return 0.0f;
  return std::exp(-static_cast<float>(d2) * inv_two_sigma2_);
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
  double sum = 0;
  for (const auto& p : points) sum += grid.likelihood(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y);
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
  const double maxd2 = params_.refine_max_distance_m * params_.refine_max_distance_m;
  for (int it = 0; it < params_.refine_iterations; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    int used = 0;
    for (const auto& q : points) {
      const double rx = c * q.x - s * q.y, ry = s * q.x + c * q.y;  // the point rotated, about the pose
      const double wx = p.x + rx, wy = p.y + ry;
      const MatchGrid::Surfel* sf = grid.nearest_surfel(wx, wy);
      if (sf == nullptr) continue;
      const double ex = wx - sf->mx, ey = wy - sf->my;
      if (ex * ex + ey * ey > maxd2) continue;
      // d(T q)/d(x, y, theta) = [1, 0, -ry; 0, 1, rx].
      if (sf->line) {
        const double r = sf->nx * ex + sf->ny * ey;
        const Eigen::Vector3d J(sf->nx, sf->ny, -sf->nx * ry + sf->ny * rx);
        H += J * J.transpose();
        b += J * r;
      } else {
        const Eigen::Vector3d Jx(1, 0, -ry), Jy(0, 1, rx);
        H += Jx * Jx.transpose() + Jy * Jy.transpose();
        b += Jx * ex + Jy * ey;
      }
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
