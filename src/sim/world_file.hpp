#pragma once
// The project's world file format (".world"): a small text format for simulator worlds, rasterised
// into wall cells (World). data/worlds/README.md shows examples.
//
//   # comment (anywhere on a line); blank lines are ignored; lengths in metres, angles in degrees
//   grid ORIGIN_X ORIGIN_Y WIDTH_M HEIGHT_M [CELL_M]
//                          the raster (optional, at most once, before any shape);
//                          default: -5 -5 10 10 0.05, the botlab 10 m x 10 m grid at 5 cm centred on (0, 0)
//   thickness T            wall thickness for the walls that follow (default 0.05)
//   wall X1 Y1 X2 Y2 [T]   one straight wall: a rectangle of thickness T around the segment, extended
//                          by T/2 beyond each end so that walls meeting at a corner close it
//   walls X1 Y1 ... Xn Yn  an open chain of walls (n >= 2) with the current thickness
//   loop X1 Y1 ... Xn Yn   a closed chain of walls (n >= 3): the last point joins the first
//   box CX CY W H [ANGLE]  a solid rectangle: centre, width (along x before rotation), height, rotation
//   polygon X1 Y1 ... Xn Yn  a solid simple polygon (n >= 3), convex or not
//
// Rasterisation: a cell is a wall when the shape overlaps the cell's interior (positive area), so a
// wall of any thickness leaves a 4-connected line of cells that no ray or robot slips through, and a
// wall whose centre line runs along cell centres with thickness <= one cell is one cell thick.
// Errors name file:line and what is wrong (unknown keyword, missing or non-numeric values, bad sizes,
// a shape entirely outside the grid, ...).
#include <stdexcept>
#include <string>

#include "sim/world.hpp"

namespace botlab {

class WorldFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses world-file text; `name` is used in error messages. Throws WorldFileError.
World parse_world_file(const std::string& text, const std::string& name);
// Reads and parses a world file. Throws WorldFileError (also when the file cannot be read).
World load_world_file(const std::string& path);

}  // namespace botlab
