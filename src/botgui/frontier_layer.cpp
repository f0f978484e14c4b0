#include "botgui/frontier_layer.hpp"

namespace botlab::gui {

std::vector<CellIndex> frontier_layer_cells(const OccupancyGrid& map, const FrontierParams& params) {
  std::vector<CellIndex> out;
  const GridGeometry& g = map.geometry();
  for (const auto& group : group_frontier_cells(g, find_frontier_cells(map, params))) {
    if (static_cast<int>(group.size()) < params.min_frontier_cells) continue;  // as find_frontiers drops them
    for (std::size_t i : group) out.push_back(g.cell_of_index(i));
  }
  return out;
}

}  // namespace botlab::gui
