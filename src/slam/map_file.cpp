#include "slam/map_file.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace botlab {
namespace {

// A cursor over the text that knows its line number, for error messages.
struct Cursor {
  const char* p;
  const char* end;
  int line = 1;
  // "Space" is std::isspace everywhere (token() stops at it), so every loop over tokens advances:
  // a '\v' or '\f' that token() stopped at but skip_space() did not skip used to loop forever.
  static bool space(char ch) { return std::isspace(static_cast<unsigned char>(ch)) != 0; }
  void skip_space() {
    while (p < end && space(*p)) {
      if (*p == '\n') ++line;
      ++p;
    }
  }
  void skip_inline_space() {
    while (p < end && *p != '\n' && space(*p)) ++p;
  }
  std::string token() {
    const char* s = p;
    while (p < end && !std::isspace(static_cast<unsigned char>(*p))) ++p;
    return std::string(s, p);
  }
};

[[noreturn]] void fail(const std::string& name, int line, const std::string& what) {
  throw MapFileError(name + ":" + std::to_string(line) + ": " + what);
}

double parse_header_number(Cursor& c, const std::string& name, const char* field) {
  c.skip_inline_space();
  if (c.p >= c.end || *c.p == '\n') fail(name, c.line, std::string("bad header: missing ") + field);
  const std::string tok = c.token();
  char* endp = nullptr;
  errno = 0;
  const double v = std::strtod(tok.c_str(), &endp);
  if (endp == tok.c_str() || *endp != '\0' || errno != 0 || !std::isfinite(v))
    fail(name, c.line, std::string("bad header: ") + field + " is not a number ('" + tok + "')");
  return v;
}

}  // namespace

OccupancyGrid parse_map(const std::string& text, const std::string& name) {
  Cursor c{text.data(), text.data() + text.size()};
  c.skip_space();
  if (c.p >= c.end) fail(name, c.line, "empty map file");
  const double ox = parse_header_number(c, name, "origin_x");
  const double oy = parse_header_number(c, name, "origin_y");
  const double w = parse_header_number(c, name, "width");
  const double h = parse_header_number(c, name, "height");
  const double res = parse_header_number(c, name, "meters_per_cell");
  c.skip_inline_space();
  if (c.p < c.end && *c.p != '\n') fail(name, c.line, "bad header: expected 5 numbers, found more");
  if (w != std::floor(w) || h != std::floor(h)) fail(name, c.line, "bad header: width and height must be integers");
  // The size as written (a header may say 1e30: converting that to an integer would be undefined).
  std::ostringstream size;
  size.precision(15);
  size << w << " x " << h;
  if (w <= 0 || h <= 0) fail(name, c.line, "bad header: size " + size.str() + " is not positive");
  if (w > kMaxMapSide || h > kMaxMapSide)
    fail(name, c.line, "bad header: size " + size.str() + " exceeds the limit of " + std::to_string(kMaxMapSide) +
                           " cells a side (refused before allocating)");
  if (!(res > 0.0) || res > 100.0) fail(name, c.line, "bad header: meters_per_cell must be in (0, 100]");

  GridGeometry g{ox, oy, res, static_cast<int>(w), static_cast<int>(h)};
  // Each cell needs at least two characters of text: refuse before allocating a grid the file cannot fill.
  if (static_cast<double>(text.size()) < 2.0 * static_cast<double>(g.num_cells()) - 1.0) {
    // Count what is there for a precise message.
    std::size_t count = 0;
    Cursor k = c;
    for (k.skip_space(); k.p < k.end; k.skip_space()) { k.token(); ++count; }
    fail(name, k.line, "too few cells: expected " + std::to_string(g.num_cells()) + ", found " +
                           std::to_string(count));
  }
  OccupancyGrid grid(g);
  auto& cells = grid.cells();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    c.skip_space();
    if (c.p >= c.end)
      fail(name, c.line, "too few cells: expected " + std::to_string(cells.size()) + ", found " + std::to_string(i));
    const char* start = c.p;
    char* endp = nullptr;
    errno = 0;
    const long v = std::strtol(start, &endp, 10);
    if (endp == start || (endp < c.end && !std::isspace(static_cast<unsigned char>(*endp)))) {
      fail(name, c.line, "cell " + std::to_string(i) + " is not an integer ('" + c.token() + "')");
    }
    if (errno != 0 || v < -128 || v > 127)
      fail(name, c.line, "cell " + std::to_string(i) + " value " + std::string(start, static_cast<const char*>(endp)) +
                             " is outside [-128, 127]");
    c.p = endp;
    cells[i] = static_cast<int8_t>(v < kLogOddsMin ? kLogOddsMin : v);
  }
  c.skip_space();
  if (c.p < c.end) fail(name, c.line, "more cells than width x height = " + std::to_string(cells.size()));
  return grid;
}

OccupancyGrid load_map(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw MapFileError(path + ": cannot open map file (" + std::strerror(errno) + ")");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_map(ss.str(), path);
}

void save_map(const std::string& path, const OccupancyGrid& grid) {
  std::ofstream f(path);
  if (!f) throw MapFileError(path + ": cannot write map file");
  const auto& g = grid.geometry();
  f.precision(10);
  f << g.origin_x << ' ' << g.origin_y << ' ' << g.width << ' ' << g.height << ' ' << g.meters_per_cell << '\n';
  std::string row;
  for (int y = 0; y < g.height; ++y) {
    row.clear();
    for (int x = 0; x < g.width; ++x) {
      if (x) row += ' ';
      row += std::to_string(static_cast<int>(grid(x, y)));
    }
    row += '\n';
    f << row;
  }
  if (!f) throw MapFileError(path + ": write failed");
}

}  // namespace botlab
