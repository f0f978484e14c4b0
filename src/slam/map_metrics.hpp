#pragma once
// Map evaluation (docs/design.md section 7), computed the same way by every tool: map correlation,
// coverage of the reachable free space, and the share of cells on which two maps disagree.
// Maps on different grids are compared cell by cell in world coordinates: every cell of the
// reference (truth) map is matched with the cell of the other map that contains its centre.
#include <cstdint>
#include <vector>

#include "slam/occupancy_grid.hpp"

namespace botlab {

struct MapComparison {
  double correlation = 0.0;      // Probabilistic Robotics section 6.5 over the cells known in both maps
  int64_t known_in_both = 0;     // cells compared by the correlation and the disagreement share
  int64_t disagreeing = 0;       // of those, occupied in one map and free in the other
  double disagreement_share = 0.0;
  double coverage = 0.0;         // share of the reachable free truth cells the map knows as free
  int64_t reachable_free = 0;    // free truth cells reachable from the start
  int64_t reachable_known_free = 0;
  bool start_found = false;      // a free truth cell was found at (or near) the start
};

struct MapCompareParams {
  double start_x = 0.0;  // where the robot started (world frame): the seed of the reachable region
  double start_y = 0.0;
  // When the start cell is not free in the truth map, the nearest free cell within this radius is used.
  double start_search_radius_m = 0.5;
};

// Map correlation (Probabilistic Robotics section 6.5, map matching): over the cells known in both
// maps, with a and b the occupancies (1 where log-odds > 0, 0 where < 0) and m their joint mean,
// rho = sum((a-m)(b-m)) / sqrt(sum((a-m)^2) sum((b-m)^2)). When either map is uniform over those cells
// (zero variance), rho is 1 if they agree everywhere and 0 otherwise; with no common cells it is 0.
// `map` is sampled at the centres of `reference`'s cells.
double map_correlation(const OccupancyGrid& map, const OccupancyGrid& reference, int64_t* known_in_both = nullptr);

// The free cells of `truth` 4-connected to the start (one byte per truth cell, 1 = reachable).
// Returns an all-zero mask when no free cell lies within the search radius of the start.
std::vector<uint8_t> reachable_free_cells(const OccupancyGrid& truth, const MapCompareParams& params = {});

// Coverage: the share of `truth`'s reachable free cells that `map` knows as free (log-odds < 0).
double coverage(const OccupancyGrid& map, const OccupancyGrid& truth, const MapCompareParams& params = {},
                int64_t* reachable = nullptr, int64_t* known_free = nullptr);

// All measures at once.
MapComparison compare_maps(const OccupancyGrid& map, const OccupancyGrid& truth, const MapCompareParams& params = {});

}  // namespace botlab
