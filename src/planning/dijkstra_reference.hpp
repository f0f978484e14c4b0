#pragma once
// A plain reference for checking A*: the traversable mask computed by brute force (every obstacle cell
// within reach of every cell, no distance transform) and Dijkstra's shortest 8-connected path length
// over it with A*'s rules (no corner cutting: a diagonal step needs both orthogonal neighbours
// traversable). Deliberately simple and slow; for tests and astar_test --check-optimal.
#include <cstdint>
#include <vector>

#include "common/grid_geometry.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab {

// 1 where the robot may stand: not occupied (log-odds > occupied_threshold), not unknown when
// unknown_is_blocked, and every obstacle cell centre more than robot_radius_m away (is_clear).
std::vector<uint8_t> brute_force_traversable(const OccupancyGrid& grid, double robot_radius_m, bool unknown_is_blocked,
                                             int occupied_threshold = 0);

// The shortest path length in metres from cell s to cell t over the mask, or a negative value when
// there is none (or s / t is not traversable).
double dijkstra_shortest_length(const std::vector<uint8_t>& traversable, const GridGeometry& geo, CellIndex s,
                                CellIndex t);

}  // namespace botlab
