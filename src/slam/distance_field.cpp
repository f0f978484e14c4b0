#include "slam/distance_field.hpp"

#include <algorithm>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace botlab {

namespace {

// Each cell's nearest obstacle by the distance from its centre to the obstacles' sites (points anywhere
// in their cells): two raster passes that hand each cell its neighbours' nearest obstacles (Danielsson's
// vector propagation; unlike an exact transform over cell centres it takes sites off the centres). -1
// for a cell whose nearest site is beyond max_distance.
template <typename Site>
std::vector<int> propagate_nearest(const GridGeometry& geo, const cv::Mat& zero_at_obstacles, Site site,
                                   float max_distance) {
  const int w = geo.width, h = geo.height;
  std::vector<int> nearest(geo.num_cells(), -1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (zero_at_obstacles.at<uint8_t>(y, x) == 0) nearest[geo.index(x, y)] = static_cast<int>(geo.index(x, y));
  auto d2 = [&](int x, int y, int k) {
    double sx, sy;
    site(k, &sx, &sy);
    const double dx = geo.cell_center_x(x) - sx, dy = geo.cell_center_y(y) - sy;
    return dx * dx + dy * dy;
  };
  auto relax = [&](int x, int y, const int (*nb)[2], int count) {
    int& best = nearest[geo.index(x, y)];
    double bd = best >= 0 ? d2(x, y, best) : std::numeric_limits<double>::infinity();
    for (int q = 0; q < count; ++q) {
      const int xx = x + nb[q][0], yy = y + nb[q][1];
      if (!geo.contains(xx, yy)) continue;
      const int k = nearest[geo.index(xx, yy)];
      if (k < 0 || k == best) continue;
      const double d = d2(x, y, k);
      if (d < bd) bd = d, best = k;
    }
  };
  // Down the rows: from the row below and the left, then from the right; up the rows: mirrored.
  static const int up_row[4][2] = {{-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  static const int down_row[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};
  static const int from_right[1][2] = {{1, 0}};
  static const int from_left[1][2] = {{-1, 0}};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) relax(x, y, up_row, 4);
    for (int x = w - 1; x >= 0; --x) relax(x, y, from_right, 1);
  }
  for (int y = h - 1; y >= 0; --y) {
    for (int x = w - 1; x >= 0; --x) relax(x, y, down_row, 4);
    for (int x = 0; x < w; ++x) relax(x, y, from_left, 1);
  }
  const double max2 = static_cast<double>(max_distance) * max_distance;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int& k = nearest[geo.index(x, y)];
      if (k >= 0 && d2(x, y, k) > max2) k = -1;
    }
  }
  return nearest;
}

}  // namespace

DistanceField::DistanceField(const OccupancyGrid& grid, const DistanceFieldParams& p, const std::vector<float>* site_xy)
    : geometry_(grid.geometry()), max_distance_(p.max_distance_m) {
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
  cv::Mat d;
  cv::distanceTransform(src, d, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const float res = static_cast<float>(grid.meters_per_cell());
  for (int y = 0; y < h; ++y) {
    const float* row = d.ptr<float>(y);
    for (int x = 0; x < w; ++x) dist_[geometry_.index(x, y)] = std::min(row[x] * res, max_distance_);
  }
  if (!p.nearest || p.inside) return;
  const GridGeometry& geo = geometry_;
  if (site_xy != nullptr) {
    auto site = [site_xy](int k, double* x, double* y) { *x = (*site_xy)[2 * k], *y = (*site_xy)[2 * k + 1]; };
    nearest_ = propagate_nearest(geo, src, site, max_distance_);
  } else {
    auto centre = [&geo](int k, double* x, double* y) {
      *x = geo.cell_center_x(k % geo.width), *y = geo.cell_center_y(k / geo.width);
    };
    nearest_ = propagate_nearest(geo, src, centre, max_distance_);
  }
}

}  // namespace botlab
