#include "slam/map_file.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <sstream>
#include <utility>

#include "common/atomic_file.hpp"
#include "common/text_input.hpp"

namespace botlab {
namespace {

// Bounds of a map file: the header line (and blank lines before it), and the text per cell ("-127 "
// is the longest a writer needs; the rest is room for other white space). The lines of cells are not
// bounded on their own: a valid map's row of kMaxMapSide cells is long.
constexpr int64_t kMaxHeaderBytes = 4096;
constexpr int64_t kMaxBytesPerCell = 16;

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

// Said when the header is not five numbers, or the file is not text: the file given is something else
// (a log, an image, a README), and the message says so before the detail.
constexpr const char* kNotAMap = "not a map file: ";

[[noreturn]] void fail(const std::string& name, int line, const std::string& what) {
  throw MapFileError(name + ":" + std::to_string(line) + ": " + what);
}

double parse_header_number(Cursor& c, const std::string& name, const char* field) {
  c.skip_inline_space();
  if (c.p >= c.end || *c.p == '\n') fail(name, c.line, std::string(kNotAMap) + "bad header: missing " + field);
  const std::string tok = c.token();
  char* endp = nullptr;
  errno = 0;
  const double v = std::strtod(tok.c_str(), &endp);
  if (endp == tok.c_str() || *endp != '\0' || errno != 0 || !std::isfinite(v))
    fail(name, c.line,
         std::string(kNotAMap) + "bad header: " + field + " is not a number (" + quote_excerpt(tok) + ")");
  return v;
}

// The header line: origin_x origin_y width height meters_per_cell, checked.
GridGeometry parse_header(Cursor& c, const std::string& name) {
  c.skip_space();
  if (c.p >= c.end) fail(name, c.line, "empty map file");
  const double ox = parse_header_number(c, name, "origin_x");
  const double oy = parse_header_number(c, name, "origin_y");
  const double w = parse_header_number(c, name, "width");
  const double h = parse_header_number(c, name, "height");
  const double res = parse_header_number(c, name, "meters_per_cell");
  c.skip_inline_space();
  if (c.p < c.end && *c.p != '\n')
    fail(name, c.line,
         std::string(kNotAMap) + "bad header: expected 5 numbers, found more (" + quote_excerpt(c.token()) + ")");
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
  return GridGeometry{ox, oy, res, static_cast<int>(w), static_cast<int>(h)};
}

}  // namespace

OccupancyGrid parse_map(const std::string& text, const std::string& name) {
  Cursor c{text.data(), text.data() + text.size()};
  const GridGeometry g = parse_header(c, name);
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
      fail(name, c.line, "cell " + std::to_string(i) + " is not an integer (" + quote_excerpt(c.token()) + ")");
    }
    if (errno != 0 || v < -128 || v > 127) {
      std::string digits(start, static_cast<const char*>(endp));  // a sign and digits: only the length to bound
      if (digits.size() > 24) digits = digits.substr(0, 24) + "...";
      fail(name, c.line, "cell " + std::to_string(i) + " value " + digits + " is outside [-128, 127]");
    }
    c.p = endp;
    cells[i] = static_cast<int8_t>(v < kLogOddsMin ? kLogOddsMin : v);
  }
  c.skip_space();
  if (c.p < c.end) fail(name, c.line, "more cells than width x height = " + std::to_string(cells.size()));
  return grid;
}

OccupancyGrid load_map(const std::string& path) {
  int64_t file_bytes = -1;
  ByteSource source;
  try {
    source = open_text_source(path, &file_bytes);  // a missing file or a directory: said as it is
  } catch (const TextInputError& e) {
    throw MapFileError(e.what());
  }
  try {
    TextLimits limits;
    limits.max_line_bytes = kMaxHeaderBytes;
    limits.max_total_bytes = kMaxHeaderBytes + kMaxBytesPerCell * int64_t{kMaxMapSide} * kMaxMapSide;
    LineReader in(path, std::move(source), limits);
    // The header (after any blank lines) says how many cells follow: the file may be as long as they
    // need at a generous number of bytes per cell, and no longer.
    std::string text, line;
    while (in.next(&line)) {
      text += line;
      text += '\n';
      if (line.find_first_not_of(" \t\r\v\f") != std::string::npos) break;
      if (static_cast<int64_t>(text.size()) > kMaxHeaderBytes)
        throw MapFileError(path + ":" + std::to_string(in.line_number()) + ": " + kNotAMap + "no header in the first " +
                           std::to_string(kMaxHeaderBytes) + " bytes");
    }
    Cursor c{text.data(), text.data() + text.size()};
    const GridGeometry g = parse_header(c, path);
    const int64_t max_bytes = kMaxHeaderBytes + kMaxBytesPerCell * static_cast<int64_t>(g.num_cells());
    in.set_max_total_bytes(max_bytes);
    if (file_bytes > 0 && file_bytes <= max_bytes) text.reserve(static_cast<size_t>(file_bytes));
    in.read_rest(&text);
    return parse_map(text, path);
  } catch (const TextInputError& e) {
    // "PATH:LINE: what" from the reader (a byte that is not text, a line or file too long): a map is text.
    const std::string what = e.what();
    const std::string prefix = path + ":";
    const std::size_t colon =
        what.compare(0, prefix.size(), prefix) == 0 ? what.find(": ", prefix.size()) : std::string::npos;
    if (colon == std::string::npos) throw MapFileError(what + " (" + kNotAMap + "not text)");
    throw MapFileError(what.substr(0, colon) + ": " + kNotAMap + what.substr(colon + 2));
  } catch (const std::bad_alloc&) {
    throw MapFileError(path + ": out of memory reading the map");
  }
}

void save_map(const std::string& path, const OccupancyGrid& grid) {
  const auto& g = grid.geometry();
  std::ostringstream header;
  header.precision(10);
  header << g.origin_x << ' ' << g.origin_y << ' ' << g.width << ' ' << g.height << ' ' << g.meters_per_cell << '\n';
  std::string text = header.str();
  text.reserve(text.size() + static_cast<size_t>(g.num_cells()) * 3);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (x) text += ' ';
      text += std::to_string(static_cast<int>(grid(x, y)));
    }
    text += '\n';
  }
  try {
    write_file_atomic(path, text);
  } catch (const FileWriteError& e) {
    throw MapFileError(e.what());
  }
}

}  // namespace botlab
