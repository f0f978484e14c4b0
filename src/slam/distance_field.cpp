#include "slam/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace botlab {

namespace {

// Each cell's nearest obstacle by the distance from its centre to the obstacles' sites (points anywhere
// in their cells): two raster passes that hand each cell its neighbours' nearest obstacles (Danielsson's
// vector propagation; unlike an exact transform over cell centres it takes sites off the centres). -1
// for a cell whose nearest site is beyond max_distance.
// The hot loop: the labels live in a grid padded by one cell of "none" (no bounds checks), "none" is a
// site at infinity (never nearer) and each cell keeps its label's squared distance (computed once), so
// every cell takes the same label as when relaxing with checks and recomputed distances.
template <typename Site>
std::vector<int> propagate_nearest(const GridGeometry& geo, const cv::Mat& zero_at_obstacles, Site site,
                                   float max_distance) {
  const int w = geo.width, h = geo.height, pw = w + 2;
  std::vector<double> cx(w), cy(h);
  for (int x = 0; x < w; ++x) cx[x] = geo.cell_center_x(x);
  for (int y = 0; y < h; ++y) cy[y] = geo.cell_center_y(y);
  // Labels: 0 none, j > 0 the j-th obstacle in raster order (its cell and site below).
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<int> cell_of(1, -1);
  std::vector<double> sxy = {inf, inf};
  std::vector<int> label(static_cast<std::size_t>(pw) * (h + 2), 0);
  std::vector<double> bd(label.size(), inf);
  for (int y = 0; y < h; ++y) {
    const uint8_t* row = zero_at_obstacles.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      if (row[x] != 0) continue;
      const int k = static_cast<int>(geo.index(x, y));
      double ox, oy;
      site(k, static_cast<int>(cell_of.size()) - 1, &ox, &oy);
      const std::size_t p = static_cast<std::size_t>(y + 1) * pw + x + 1;
      label[p] = static_cast<int>(cell_of.size());
      cell_of.push_back(k), sxy.push_back(ox), sxy.push_back(oy);
      const double dx = cx[x] - ox, dy = cy[y] - oy;
      bd[p] = dx * dx + dy * dy;
    }
  }
  const double* sites = sxy.data();
  auto relax = [&](int x, int y, const std::ptrdiff_t* nb, int count) {
    const std::size_t p = static_cast<std::size_t>(y + 1) * pw + x + 1;
    int best = label[p];
    double b = bd[p];
    const double px = cx[x], py = cy[y];
    for (int q = 0; q < count; ++q) {
      const int k = label[p + nb[q]];
      if (k == best) continue;
      const double dx = px - sites[2 * k], dy = py - sites[2 * k + 1];
      const double d = dx * dx + dy * dy;
      const bool nearer = d < b;
      b = nearer ? d : b;
      best = nearer ? k : best;
    }
    label[p] = best, bd[p] = b;
  };
  // Down the rows: from the row below and the left, then from the right; up the rows: mirrored.
  const std::ptrdiff_t up_row[4] = {-1, -pw - 1, -pw, -pw + 1};
  const std::ptrdiff_t down_row[4] = {1, pw + 1, pw, pw - 1};
  const std::ptrdiff_t from_right[1] = {1};
  const std::ptrdiff_t from_left[1] = {-1};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) relax(x, y, up_row, 4);
    for (int x = w - 1; x >= 0; --x) relax(x, y, from_right, 1);
  }
  for (int y = h - 1; y >= 0; --y) {
    for (int x = w - 1; x >= 0; --x) relax(x, y, down_row, 4);
    for (int x = 0; x < w; ++x) relax(x, y, from_left, 1);
  }
  const double max2 = static_cast<double>(max_distance) * max_distance;
  std::vector<int> nearest(geo.num_cells(), -1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y + 1) * pw + x + 1;
      if (label[p] > 0 && !(bd[p] > max2)) nearest[geo.index(x, y)] = cell_of[label[p]];
    }
  }
  return nearest;
}

// The exact squared Euclidean distance, in cells, from every cell centre to the nearest zero cell's
// centre (Felzenszwalb and Huttenlocher, "Distance transforms of sampled functions", 2012): a 1-D
// transform down each column, then the lower envelope of parabolas along each row, in integers (the
// breakpoints compared as exact fractions), so every value is the exact minimum. A column without a
// zero gets a value above any real one (it never wins). False, with `out` untouched, when there is no
// zero at all. Values of `cap` and above may come out as any value >= cap (the caller
// clamps them all alike): the rows leave out the columns whose own value reaches cap.
bool squared_distance_transform(const cv::Mat& zero_at_sources, int32_t cap, std::vector<int32_t>* out) {
  const int w = zero_at_sources.cols, h = zero_at_sources.rows;
  bool any_zero = false;
  for (int y = 0; y < h && !any_zero; ++y)
    for (int x = 0; x < w && !any_zero; ++x) any_zero = zero_at_sources.ptr<uint8_t>(y)[x] == 0;
  if (!any_zero) return false;
  // Above any real squared distance (int32: grids below 23000 cells a side).
  const int32_t far = static_cast<int32_t>(
      std::min<int64_t>(2 * (static_cast<int64_t>(w) * w + static_cast<int64_t>(h) * h) + 1, INT32_MAX));
  out->assign(static_cast<std::size_t>(w) * h, far);
  std::vector<int32_t>& d = *out;
  // Down and up the rows, each column's nearest zero row so far.
  std::vector<int> last(w, -1);
  for (int y = 0; y < h; ++y) {
    const uint8_t* src = zero_at_sources.ptr<uint8_t>(y);
    int32_t* row = &d[static_cast<std::size_t>(y) * w];
    for (int x = 0; x < w; ++x) {
      if (src[x] == 0) last[x] = y;
      if (last[x] >= 0) row[x] = (y - last[x]) * (y - last[x]);
    }
  }
  last.assign(w, -1);
  for (int y = h - 1; y >= 0; --y) {
    const uint8_t* src = zero_at_sources.ptr<uint8_t>(y);
    int32_t* row = &d[static_cast<std::size_t>(y) * w];
    for (int x = 0; x < w; ++x) {
      if (src[x] == 0) last[x] = y;
      if (last[x] >= 0) row[x] = std::min(row[x], (last[x] - y) * (last[x] - y));
    }
  }
  // The envelope: parabola v[i] is the lowest from zn[i] / zd[i] (zd > 0) to the next breakpoint.
  std::vector<int64_t> f(w), zn(w + 1), zd(w + 1);
  std::vector<int> v(w);
  for (int y = 0; y < h; ++y) {
    int32_t* row = &d[static_cast<std::size_t>(y) * w];
    for (int x = 0; x < w; ++x) f[x] = row[x];
    int q0 = 0;
    while (q0 < w && f[q0] >= cap) ++q0;
    if (q0 == w) {
      std::fill(row, row + w, cap);
      continue;
    }
    int k = 0;
    v[0] = q0;
    for (int q = q0 + 1; q < w; ++q) {
      if (f[q] >= cap) continue;
      // Where the parabolas from q and v[k] cross: n / dd, dd > 0; v[k] is hidden when that is at or
      // before v[k]'s own start.
      int64_t n, dd;
      for (;;) {
        const int p = v[k];
        n = (f[q] + static_cast<int64_t>(q) * q) - (f[p] + static_cast<int64_t>(p) * p);
        dd = 2 * static_cast<int64_t>(q - p);
        if (k == 0 || n * zd[k] > zn[k] * dd) break;
        --k;
      }
      ++k;
      v[k] = q, zn[k] = n, zd[k] = dd;
    }
    const int top = k;
    k = 0;
    for (int q = 0; q < w; ++q) {
      while (k < top && zn[k + 1] < static_cast<int64_t>(q) * zd[k + 1]) ++k;
      const int p = v[k];
      row[q] = static_cast<int32_t>(static_cast<int64_t>(q - p) * (q - p) + f[p]);
    }
  }
  return true;
}

// The smallest squared distance in cells that clamps to max_distance (sqrt in float, times the
// resolution): all larger ones clamp too. No cap for distances too far to be exact in a float.
int32_t clamp_cap(float res, float max_distance) {
  const double c = static_cast<double>(max_distance) / res;
  if (!(c < 4000)) return std::numeric_limits<int32_t>::max();
  int32_t n = std::max<int32_t>(0, static_cast<int32_t>(c * c) - 4);
  while (!(std::sqrt(static_cast<float>(n)) * res >= max_distance)) ++n;
  return n;
}

}  // namespace

DistanceField::DistanceField(const OccupancyGrid& grid, const DistanceFieldParams& p, const std::vector<float>* site_xy)
    : geometry_(grid.geometry()), max_distance_(p.max_distance_m) {
  init(grid, p, site_xy, nullptr);
}

DistanceField DistanceField::with_obstacle_sites(const OccupancyGrid& grid, const DistanceFieldParams& p,
                                                 const std::vector<float>& obstacle_site_xy) {
  DistanceField d;
  d.geometry_ = grid.geometry();
  d.max_distance_ = p.max_distance_m;
  d.init(grid, p, nullptr, &obstacle_site_xy);
  return d;
}

void DistanceField::init(const OccupancyGrid& grid, const DistanceFieldParams& p, const std::vector<float>* site_xy,
                         const std::vector<float>* obstacle_site_xy) {
  const int w = grid.width(), h = grid.height();
  // distanceTransform measures the distance to the nearest zero pixel: obstacles are 0, the rest 1.
  cv::Mat src(h, w, CV_8UC1);
  no_obstacles_ = true;
  for (int y = 0; y < h; ++y) {
    uint8_t* row = src.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const int8_t v = grid(x, y);
      const bool obstacle = v > p.occupied_threshold || (p.unknown_is_obstacle && v == 0);
      // inside: the obstacles measure to the nearest free cell (the free cells are the zeros).
      row[x] = obstacle != p.inside ? 0 : 1;
      no_obstacles_ = no_obstacles_ && !obstacle;
    }
  }
  dist_.assign(grid.num_cells(), p.inside ? 0.0f : max_distance_);
  if (no_obstacles_) return;
  const float res = static_cast<float>(grid.meters_per_cell());
  if (!p.nearest || p.inside) {
    cv::Mat d;
    cv::distanceTransform(src, d, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    for (int y = 0; y < h; ++y) {
      const float* row = d.ptr<float>(y);
      for (int x = 0; x < w; ++x) dist_[geometry_.index(x, y)] = std::min(row[x] * res, max_distance_);
    }
    return;
  }
  // With `nearest` (the scan matcher's grids: few obstacles, a short clamp) the integer transform, which
  // skips the columns beyond the clamp; the same values as OpenCV's exact one (cv::distanceTransform,
  // DIST_MASK_PRECISE): the float square root of the exact squared distance.
  const int32_t cap = clamp_cap(res, max_distance_);
  const auto metres = [&](float n) { return std::min(std::sqrt(n) * res, max_distance_); };
  std::vector<int32_t> d2;
  if (!squared_distance_transform(src, cap, &d2)) {
    // No source cell at all: OpenCV's "infinite" distance, 1e15 squared cells.
    dist_.assign(dist_.size(), metres(1e15f));
  } else if (cap <= 65536) {
    // Few distinct values below the cap: a table (the same floats); the cap and above clamp.
    std::vector<float> table(cap);
    for (int32_t n = 0; n < cap; ++n) table[n] = metres(static_cast<float>(n));
    for (std::size_t i = 0; i < d2.size(); ++i) dist_[i] = d2[i] < cap ? table[d2[i]] : max_distance_;
  } else {
    for (std::size_t i = 0; i < d2.size(); ++i) dist_[i] = metres(static_cast<float>(d2[i]));
  }
  const GridGeometry& geo = geometry_;
  if (obstacle_site_xy != nullptr) {
    auto site = [obstacle_site_xy](int, int j, double* x, double* y) {
      *x = (*obstacle_site_xy)[2 * j], *y = (*obstacle_site_xy)[2 * j + 1];
    };
    nearest_ = propagate_nearest(geo, src, site, max_distance_);
  } else if (site_xy != nullptr) {
    auto site = [site_xy](int k, int, double* x, double* y) { *x = (*site_xy)[2 * k], *y = (*site_xy)[2 * k + 1]; };
    nearest_ = propagate_nearest(geo, src, site, max_distance_);
  } else {
    auto centre = [&geo](int k, int, double* x, double* y) {
      *x = geo.cell_center_x(k % geo.width), *y = geo.cell_center_y(k / geo.width);
    };
    nearest_ = propagate_nearest(geo, src, centre, max_distance_);
  }
}

}  // namespace botlab
