// libFuzzer target: the .map reader (parse_map) on arbitrary text. Accepted maps must be consistent;
// everything else must be a MapFileError naming the input and a line.
#include <string>

#include "fuzz_support.hpp"
#include "slam/map_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const botlab::OccupancyGrid grid = botlab::parse_map(text, "fuzz.map");
    const auto& g = grid.geometry();
    FUZZ_CHECK(g.width > 0 && g.height > 0 && g.width <= botlab::kMaxMapSide && g.height <= botlab::kMaxMapSide);
    FUZZ_CHECK(g.meters_per_cell > 0.0);
    FUZZ_CHECK(grid.num_cells() == static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height));
    for (const int8_t c : grid.cells()) FUZZ_CHECK(c >= botlab::kLogOddsMin);
  } catch (const botlab::MapFileError& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("fuzz.map:", 0) == 0);
  }
  return 0;
}
