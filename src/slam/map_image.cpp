#include "slam/map_image.hpp"

namespace botlab {

cv::Mat map_to_gray(const OccupancyGrid& grid) {
  cv::Mat img(grid.height(), grid.width(), CV_8UC1);
  for (int y = 0; y < grid.height(); ++y) {
    uint8_t* row = img.ptr<uint8_t>(grid.height() - 1 - y);
    for (int x = 0; x < grid.width(); ++x) row[x] = static_cast<uint8_t>(127 - grid(x, y));
  }
  return img;
}

}  // namespace botlab
