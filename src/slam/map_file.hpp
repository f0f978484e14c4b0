#pragma once
// THE reader and writer of botlab's .map format:
//   line 1: origin_x origin_y width height meters_per_cell
//   then height lines of width integers (log-odds), row 0 (lowest y) first.
#include <stdexcept>
#include <string>

#include "slam/occupancy_grid.hpp"

namespace botlab {

// Grids larger than this on either side are refused before anything is allocated.
constexpr int kMaxMapSide = 20000;

class MapFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads a .map file. Throws MapFileError whose message names the file, the line and what is wrong
// (missing file, bad header, zero/negative/absurd size, too few or too many cells, non-numeric cells,
// values outside [-128, 127]). -128 is read as -127.
OccupancyGrid load_map(const std::string& path);
// Parses .map text; `name` is used in error messages.
OccupancyGrid parse_map(const std::string& text, const std::string& name);
// Writes a .map file. Throws MapFileError on failure.
void save_map(const std::string& path, const OccupancyGrid& grid);

}  // namespace botlab
