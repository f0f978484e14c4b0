#include "slam/distance_field.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace botlab {

DistanceField::DistanceField(const OccupancyGrid& grid, const DistanceFieldParams& p)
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
}

}  // namespace botlab
