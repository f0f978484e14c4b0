// libFuzzer target: occupancy_grid_t from arbitrary bytes, then the entry check grid_from_msg.
// An accepted grid has a usable geometry and log-odds in [-127, 127].
#include <cmath>
#include <string>

#include "fuzz_support.hpp"
#include "slam/map_file.hpp"
#include "slam/occupancy_grid_msg.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  occupancy_grid_t msg;
  if (!botlab::fuzz::decode(data, size, &msg)) return 0;
  botlab::OccupancyGrid grid;
  std::string error;
  if (!botlab::grid_from_msg(msg, &grid, &error)) {
    FUZZ_CHECK(!error.empty());
    return 0;
  }
  const auto& g = grid.geometry();
  FUZZ_CHECK(g.width > 0 && g.height > 0 && g.width <= botlab::kMaxMapSide && g.height <= botlab::kMaxMapSide);
  FUZZ_CHECK(std::isfinite(g.origin_x) && std::isfinite(g.origin_y));
  FUZZ_CHECK(std::isfinite(g.meters_per_cell) && g.meters_per_cell > 0.0);
  FUZZ_CHECK(grid.num_cells() == static_cast<size_t>(g.width) * static_cast<size_t>(g.height));
  for (const int8_t c : grid.cells()) FUZZ_CHECK(c >= botlab::kLogOddsMin);
  return 0;
}
