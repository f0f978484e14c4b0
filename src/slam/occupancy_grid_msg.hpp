#pragma once
// OccupancyGrid <-> occupancy_grid_t.
#include <string>

#include <lcmtypes/occupancy_grid_t.hpp>

#include "slam/occupancy_grid.hpp"

namespace botlab {

occupancy_grid_t grid_to_msg(const OccupancyGrid& grid, int64_t utime);
// Returns false and sets *error when the message is inconsistent (sizes, cell count, resolution).
bool grid_from_msg(const occupancy_grid_t& msg, OccupancyGrid* out, std::string* error);

}  // namespace botlab
