#pragma once
// Map export for other tools: PNG (graded grey, slam/map_image.hpp) and the PGM + YAML pair that ROS
// map_server / map_saver use. Throws MapFileError (slam/map_file.hpp) naming the file on failure.
#include <string>

#include "slam/occupancy_grid.hpp"

namespace botlab {

// ROS map_server's trinary pixel values (as map_saver writes them).
constexpr int kPgmOccupied = 0;
constexpr int kPgmFree = 254;
constexpr int kPgmUnknown = 205;

// The map as a grey PNG: black = confidently occupied, grey = unknown, white = confidently free.
void save_map_png(const std::string& path, const OccupancyGrid& grid);

// Writes `pgm_path` (binary P5, row 0 = top of the map) and the YAML beside it (same name, .yaml).
// The PGM is trinary like map_saver's: log-odds > 0 -> 0, < 0 -> 254, unknown -> 205, so that
// map_server with occupied_thresh 0.65 and free_thresh 0.196 classifies every cell as this project
// does (> 0 occupied, < 0 free). Returns the YAML path.
std::string save_map_pgm_yaml(const std::string& pgm_path, const OccupancyGrid& grid);

// The YAML text map_server reads: image, resolution, origin [x, y, 0], negate 0, thresholds.
std::string ros_map_yaml(const std::string& image_file, const OccupancyGrid& grid);

}  // namespace botlab
