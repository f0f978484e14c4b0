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
  // The moments only of the cells that got points: `slot` names each one's entry in `sums`.
  std::vector<int> slot(geo.num_cells(), -1);
  std::vector<CellMoments> sums;
  sums.reserve(points.size());
  for (const auto& p : points) {
    const CellIndex c = geo.world_to_cell(p.x, p.y);
    if (!geo.contains(c)) continue;
    occ(c.x, c.y) = 1;
    // Moments relative to the cell centre (small numbers: no cancellation in the covariance).
    const double dx = p.x - geo.cell_center_x(c.x), dy = p.y - geo.cell_center_y(c.y);
    int& k = slot[geo.index(c)];
    if (k < 0) k = static_cast<int>(sums.size()), sums.emplace_back();
    double* s = sums[k].m;
    s[0] += 1, s[1] += dx, s[2] += dy, s[3] += dx * dx, s[4] += dx * dy, s[5] += dy * dy;
  }
  g.build(occ, slot, sums, params);
  return g;
}

MatchGrid MatchGrid::from_grid(const OccupancyGrid& grid, const MatchGridParams& params) {
  MatchGrid g;
  // Each obstacle cell is one point at its centre.
  std::vector<int> slot(grid.num_cells(), -1);
  std::vector<CellMoments> sums;
  for (std::size_t i = 0; i < grid.num_cells(); ++i)
    if (grid.at_index(i) > 0) {
      slot[i] = static_cast<int>(sums.size());
      sums.emplace_back().m[0] = 1;
    }
  g.build(grid, slot, sums, params);
  return g;
}

void MatchGrid::build(const OccupancyGrid& occ, const std::vector<int>& slot, const std::vector<CellMoments>& sums,
                      const MatchGridParams& params) {
  geo_ = occ.geometry();
  max_distance_ = params.max_distance_m;
  // Surfels: the mean of each obstacle cell's points; the normal from the points of its 3 x 3 cells.
  const int w = geo_.width, h = geo_.height;
  const double res = geo_.meters_per_cell;
  surfels_.clear();
  std::vector<int> surfel_of_cell(geo_.num_cells(), -1);
  // The distance field's sites, one per obstacle cell in raster order: its surfel's mean.
  std::vector<float> site_xy;
  site_xy.reserve(2 * sums.size());
  const auto moments = [&](int x, int y) -> const double* {
    if (!geo_.contains(x, y) || occ(x, y) <= 0) return nullptr;
    const int k = slot[geo_.index(x, y)];
    if (k < 0 || sums[k].m[0] <= 0) return nullptr;
    return sums[k].m;
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (occ(x, y) <= 0) continue;
      const double* s = moments(x, y);
      if (s == nullptr) {
        site_xy.push_back(0.0f), site_xy.push_back(0.0f);
        continue;
      }
      Surfel sf;
      sf.mx = static_cast<float>(geo_.cell_center_x(x) + s[1] / s[0]);
      sf.my = static_cast<float>(geo_.cell_center_y(y) + s[2] / s[0]);
      // Moments of the 3 x 3 neighbourhood about this cell's centre.
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
      for (int j = -1; j <= 1; ++j) {
        for (int i = -1; i <= 1; ++i) {
          const double* t = moments(x + i, y + j);
          if (t == nullptr) continue;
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
      surfel_of_cell[geo_.index(x, y)] = static_cast<int>(surfels_.size());
      surfels_.push_back(sf);
      site_xy.push_back(sf.mx), site_xy.push_back(sf.my);
    }
  }
  // Each cell's nearest surfel: the distance field's nearest obstacle, with the surfel means as the sites.
  const DistanceField df = DistanceField::with_obstacle_sites(
      occ, {.max_distance_m = params.max_distance_m, .nearest = true}, site_xy);
  const std::vector<float>& dist = df.values();
  like_.resize(dist.size());
  inv_two_sigma2_ = 1.0f / (2.0f * params.sigma_m * params.sigma_m);
  // The distances take few values (whole-cell offsets, clamped): the last one's likelihood is reused.
  float last_d = 0.0f, last_like = std::exp(-last_d * last_d * inv_two_sigma2_);
  for (std::size_t i = 0; i < dist.size(); ++i) {
    if (dist[i] != last_d) last_d = dist[i], last_like = std::exp(-last_d * last_d * inv_two_sigma2_);
    like_[i] = last_like;
  }
  nearest_.assign(geo_.num_cells(), -1);
  for (std::size_t i = 0; i < nearest_.size(); ++i) {
    const int cell = df.nearest_obstacle(i);
    if (cell >= 0) nearest_[i] = surfel_of_cell[cell];
  }
  build_pools();
}

namespace {

// A separable max filter over windows of `taps` samples `gap` apart: out(p) = the largest of
// in(p - (taps - 1) gap), ..., in(p - gap), in(p) along x, then the same along y, with 0 outside `in`
// (w x h); `out` is (w + (taps - 1) gap) x (h + (taps - 1) gap).
void max_filter(const std::vector<float>& in, int w, int h, int taps, int gap, std::vector<float>* row,
                std::vector<float>* along_x, std::vector<float>* out) {
  const int grow = (taps - 1) * gap, ow = w + grow, oh = h + grow;
  along_x->assign(static_cast<std::size_t>(ow) * h, 0.0f);
  row->assign(ow + grow, 0.0f);
  for (int y = 0; y < h; ++y) {
    std::copy(&in[static_cast<std::size_t>(y) * w], &in[static_cast<std::size_t>(y) * w] + w, row->begin() + grow);
    float* o = &(*along_x)[static_cast<std::size_t>(y) * ow];
    const float* r = row->data();
    for (int j = 0; j < taps; ++j)
      for (int p = 0; p < ow; ++p) o[p] = std::max(o[p], r[p + j * gap]);
  }
  out->assign(static_cast<std::size_t>(ow) * oh, 0.0f);
  for (int py = 0; py < oh; ++py) {
    float* o = &(*out)[static_cast<std::size_t>(py) * ow];
    for (int j = 0; j < taps; ++j) {
      const int y = py - j * gap;
      if (y < 0 || y >= h) continue;
      const float* a = &(*along_x)[static_cast<std::size_t>(y) * ow];
      for (int p = 0; p < ow; ++p) o[p] = std::max(o[p], a[p]);
    }
  }
}

}  // namespace

void MatchGrid::build_pools() {
  // The fine pool from the cells (4 taps 1 apart), the coarse one from the fine (4 taps 4 apart).
  static_assert(kPoolCells[1] == 4 * kPoolCells[0], "the coarse pool is 4 x 4 fine windows");
  const int w = geo_.width, h = geo_.height;
  std::vector<float> row, along_x;
  max_filter(like_, w, h, kPoolCells[0], 1, &row, &along_x, &pool_[0].max);
  pool_[0].width = w + kPoolCells[0] - 1, pool_[0].height = h + kPoolCells[0] - 1;
  max_filter(pool_[0].max, pool_[0].width, pool_[0].height, 4, kPoolCells[0], &row, &along_x, &pool_[1].max);
  pool_[1].width = w + kPoolCells[1] - 1, pool_[1].height = h + kPoolCells[1] - 1;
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
  // Branch and bound, two levels: per theta, blocks of shifts bounded by the coarse pool, then their
  // sub-blocks by the fine pool, then the candidates of the sub-blocks that can still win; the best
  // bounds first, so that the best so far rises early.
  const int side = 2 * nxy + 1;
  const int fine = std::max(1, (MatchGrid::kPoolCells[0] - 1) / step + 1);
  const int coarse = fine * std::max(1, ((MatchGrid::kPoolCells[1] - 1) / step + 1) / fine);
  const auto by_bound = [](const Block& a, const Block& b) { return a.bound > b.bound; };
  blocks_.clear();
  for (int t = 0; t < static_cast<int>(n_theta); ++t)
    for (int iy0 = -nxy; iy0 <= nxy; iy0 += coarse)
      for (int ix0 = -nxy; ix0 <= nxy; ix0 += coarse)
        blocks_.push_back(bound_block(grid, 1, t, ix0, iy0, coarse, nxy, nth, step, np));
  std::sort(blocks_.begin(), blocks_.end(), by_bound);
  // The exhaustive search's best: the first candidate (theta, then y, then x) with the highest score.
  double best = -1;
  long best_order = -1;
  int best_t = nth, best_dx = 0, best_dy = 0;
  for (const Block& cb : blocks_) {
    if (cb.bound < best) break;
    sub_blocks_.clear();
    for (int iy0 = cb.iy0; iy0 <= std::min(nxy, cb.iy0 + coarse - 1); iy0 += fine)
      for (int ix0 = cb.ix0; ix0 <= std::min(nxy, cb.ix0 + coarse - 1); ix0 += fine)
        sub_blocks_.push_back(bound_block(grid, 0, cb.t, ix0, iy0, fine, nxy, nth, step, np));
    std::sort(sub_blocks_.begin(), sub_blocks_.end(), by_bound);
    for (const Block& blk : sub_blocks_) {
      if (blk.bound < best) break;
      const std::size_t t = blk.t;
      const int* row = &cells_[t * np * 2];
      for (int iy = blk.iy0; iy <= std::min(nxy, blk.iy0 + fine - 1); ++iy) {
        for (int ix = blk.ix0; ix <= std::min(nxy, blk.ix0 + fine - 1); ++ix) {
          const int dx = ix * step, dy = iy * step;
          double sum = 0;
          for (std::size_t i = 0; i < np; ++i) sum += grid.likelihood_or_zero(row[2 * i] + dx, row[2 * i + 1] + dy);
          sum *= prior_theta_[t] * prior_xy_[ix + nxy] * prior_xy_[iy + nxy];
          // Ties (flat score) prefer the candidate nearest the guess.
          const double pen = 1e-9 * (std::abs(ix) + std::abs(iy) + std::abs(static_cast<int>(t) - nth));
          const double score = sum - pen;
          const long order = (static_cast<long>(t) * side + (iy + nxy)) * side + (ix + nxy);
          if (score > best || (score == best && order < best_order))
            best = score, best_order = order, best_t = static_cast<int>(t), best_dx = dx, best_dy = dy;
        }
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

ScanMatcher::Block ScanMatcher::bound_block(const MatchGrid& grid, int level, int t, int ix0, int iy0, int size,
                                            int nxy, int nth, int step, std::size_t np) const {
  // The pooled likelihood at a point's cell for the block's first shift bounds its likelihood at every
  // shift of the block (they lie within the pool's window); sums, products and differences of
  // non-negative doubles round monotonically, so the bound, computed like a score (same order), is not
  // below any of the block's scores.
  const int ix1 = std::min(nxy, ix0 + size - 1), iy1 = std::min(nxy, iy0 + size - 1);
  double prior = 0;
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix) prior = std::max(prior, prior_theta_[t] * prior_xy_[ix + nxy] * prior_xy_[iy + nxy]);
  const int near_x = ix0 <= 0 && ix1 >= 0 ? 0 : std::min(std::abs(ix0), std::abs(ix1));
  const int near_y = iy0 <= 0 && iy1 >= 0 ? 0 : std::min(std::abs(iy0), std::abs(iy1));
  const double pen = 1e-9 * (near_x + near_y + std::abs(t - nth));
  const int* row = &cells_[static_cast<std::size_t>(t) * np * 2];
  const int dx = ix0 * step, dy = iy0 * step;
  double sum = 0;
  for (std::size_t i = 0; i < np; ++i) sum += grid.pooled_likelihood_or_zero(level, row[2 * i] + dx, row[2 * i + 1] + dy);
  sum *= prior;
  return {sum - pen, t, ix0, iy0};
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
