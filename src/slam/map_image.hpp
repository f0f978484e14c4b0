#pragma once
// THE map-to-image conversion (PNG export, PGM export, the viewer): black = confidently occupied,
// grey = unknown, white = confidently free. Image row 0 is the top of the map (highest y).
#include <opencv2/core.hpp>

#include "slam/occupancy_grid.hpp"

namespace botlab {

// One 8-bit grey pixel per cell: 127 - log-odds, so -127 -> 254 (white), 0 -> 127 (grey), 127 -> 0.
cv::Mat map_to_gray(const OccupancyGrid& grid);

}  // namespace botlab
