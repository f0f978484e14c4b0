#pragma once
// The frontier cells the viewer shows: the planning library's frontier detection and grouping
// (planning/frontiers.hpp), keeping the groups the explorer would keep for their size.
#include <vector>

#include "common/grid_geometry.hpp"
#include "planning/frontiers.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab::gui {

std::vector<CellIndex> frontier_layer_cells(const OccupancyGrid& map, const FrontierParams& params = {});

}  // namespace botlab::gui
