#include "sim/world_file.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "common/text_input.hpp"
#include "slam/map_file.hpp"

namespace botlab {
namespace {

struct Pt {
  double x, y;
};

constexpr double kPi = 3.14159265358979323846;

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// Projection interval of points onto an axis.
void project(const std::vector<Pt>& pts, double ax, double ay, double* lo, double* hi) {
  *lo = *hi = pts[0].x * ax + pts[0].y * ay;
  for (const Pt& p : pts) {
    const double v = p.x * ax + p.y * ay;
    *lo = std::min(*lo, v);
    *hi = std::max(*hi, v);
  }
}

// Separating-axis test between a convex shape (polygon or segment, >= 2 points) and the open cell
// square [x0, x0+res] x [y0, y0+res]: true when they share a region of positive area (or, for a
// segment, when it passes through the open interior).
bool convex_overlaps_cell(const std::vector<Pt>& shape, double x0, double y0, double res) {
  const double eps = 1e-9 * res;
  double lo, hi;
  project(shape, 1, 0, &lo, &hi);
  if (hi <= x0 + eps || lo >= x0 + res - eps) return false;
  project(shape, 0, 1, &lo, &hi);
  if (hi <= y0 + eps || lo >= y0 + res - eps) return false;
  const std::vector<Pt> cell = {{x0, y0}, {x0 + res, y0}, {x0 + res, y0 + res}, {x0, y0 + res}};
  const std::size_t n = shape.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Pt& a = shape[i];
    const Pt& b = shape[(i + 1) % n];
    const double nx = -(b.y - a.y), ny = b.x - a.x;
    const double len = std::hypot(nx, ny);
    if (len == 0) continue;
    double slo, shi, clo, chi;
    project(shape, nx / len, ny / len, &slo, &shi);
    project(cell, nx / len, ny / len, &clo, &chi);
    if (shi <= clo + eps || chi <= slo + eps) return false;
  }
  return true;
}

bool point_in_polygon(const std::vector<Pt>& poly, double x, double y) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Pt& a = poly[i];
    const Pt& b = poly[j];
    if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

class Rasteriser {
 public:
  Rasteriser(const GridGeometry& g) : g_(g), walls_(g.num_cells(), 0) {}

  // Marks the cells a convex shape overlaps; returns how many cells of the grid it touched.
  int fill_convex(const std::vector<Pt>& shape) {
    int touched = 0;
    for_cells_in_bbox(shape, [&](int cx, int cy, double x0, double y0) {
      if (convex_overlaps_cell(shape, x0, y0, g_.meters_per_cell)) {
        walls_[g_.index(cx, cy)] = 1;
        ++touched;
      }
    });
    return touched;
  }

  // A solid simple polygon: cells whose centre is inside, plus cells its edges pass through.
  int fill_polygon(const std::vector<Pt>& poly) {
    int touched = 0;
    const double res = g_.meters_per_cell;
    for_cells_in_bbox(poly, [&](int cx, int cy, double x0, double y0) {
      if (point_in_polygon(poly, x0 + 0.5 * res, y0 + 0.5 * res)) {
        walls_[g_.index(cx, cy)] = 1;
        ++touched;
      }
    });
    for (std::size_t i = 0; i < poly.size(); ++i) touched += fill_convex({poly[i], poly[(i + 1) % poly.size()]});
    return touched;
  }

  std::vector<uint8_t> take() { return std::move(walls_); }

 private:
  template <class Fn>
  void for_cells_in_bbox(const std::vector<Pt>& shape, Fn fn) {
    double xlo = shape[0].x, xhi = xlo, ylo = shape[0].y, yhi = ylo;
    for (const Pt& p : shape) {
      xlo = std::min(xlo, p.x), xhi = std::max(xhi, p.x);
      ylo = std::min(ylo, p.y), yhi = std::max(yhi, p.y);
    }
    const CellIndex lo = g_.world_to_cell(xlo, ylo), hi = g_.world_to_cell(xhi, yhi);
    for (int cy = std::max(lo.y, 0); cy <= std::min(hi.y, g_.height - 1); ++cy)
      for (int cx = std::max(lo.x, 0); cx <= std::min(hi.x, g_.width - 1); ++cx)
        fn(cx, cy, g_.origin_x + cx * g_.meters_per_cell, g_.origin_y + cy * g_.meters_per_cell);
  }

  GridGeometry g_;
  std::vector<uint8_t> walls_;
};

// The rectangle of a wall segment with square ends.
std::vector<Pt> wall_rectangle(Pt a, Pt b, double t) {
  double ux = b.x - a.x, uy = b.y - a.y;
  const double len = std::hypot(ux, uy);
  ux /= len, uy /= len;
  const double h = 0.5 * t;
  const double nx = -uy * h, ny = ux * h;
  a = {a.x - ux * h, a.y - uy * h};
  b = {b.x + ux * h, b.y + uy * h};
  return {{a.x + nx, a.y + ny}, {b.x + nx, b.y + ny}, {b.x - nx, b.y - ny}, {a.x - nx, a.y - ny}};
}

class Parser {
 public:
  explicit Parser(const std::string& name) : name_(name) {}

  World parse(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      ++line_no_;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      std::istringstream words(line);
      std::string keyword;
      if (!(words >> keyword)) continue;
      std::vector<double> v = numbers(words, keyword);
      statement(keyword, v);
    }
    if (shapes_ == 0) fail_at(0, "the world has no walls (no wall, walls, loop, box or polygon statement)");
    ensure_raster();
    return World(geometry_, raster_->take());
  }

 private:
  [[noreturn]] void fail_at(int line, const std::string& what) const {
    throw WorldFileError(name_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what) const { fail_at(line_no_, what); }

  std::vector<double> numbers(std::istringstream& words, const std::string& keyword) const {
    std::vector<double> v;
    std::string w;
    while (words >> w) {
      char* end = nullptr;
      const double d = std::strtod(w.c_str(), &end);
      if (end == w.c_str() || *end != '\0' || !std::isfinite(d))
        fail(quote_excerpt(keyword) + ": " + quote_excerpt(w) + " is not a number");
      v.push_back(d);
    }
    return v;
  }

  void need(const std::string& kw, const std::vector<double>& v, std::size_t lo, std::size_t hi) const {
    if (v.size() < lo || v.size() > hi) {
      const std::string expect = lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi);
      fail("'" + kw + "' takes " + expect + " numbers, got " + std::to_string(v.size()));
    }
  }

  std::vector<Pt> points(const std::string& kw, const std::vector<double>& v, std::size_t min_points) const {
    if (v.size() % 2 != 0) fail("'" + kw + "' takes x y pairs, got an odd count (" + std::to_string(v.size()) + ")");
    if (v.size() / 2 < min_points)
      fail("'" + kw + "' needs at least " + std::to_string(min_points) + " points, got " + std::to_string(v.size() / 2));
    std::vector<Pt> p;
    for (std::size_t i = 0; i < v.size(); i += 2) p.push_back({v[i], v[i + 1]});
    return p;
  }

  void ensure_raster() {
    if (!raster_) raster_ = std::make_unique<Rasteriser>(geometry_);
  }

  void touched(int cells) const {
    if (cells == 0) fail("the shape covers no cell of the grid (outside it, or of zero size)");
  }

  void add_wall(Pt a, Pt b, double t) {
    if (a.x == b.x && a.y == b.y) fail("a wall from a point to itself");
    touched(raster_->fill_convex(wall_rectangle(a, b, t)));
  }

  void statement(const std::string& kw, const std::vector<double>& v) {
    if (kw == "grid") return grid(v);
    if (kw == "thickness") {
      need(kw, v, 1, 1);
      if (v[0] <= 0 || v[0] > 5) fail("thickness must be in (0, 5] m, got " + num(v[0]));
      thickness_ = v[0];
      return;
    }
    ensure_raster();
    ++shapes_;
    if (kw == "wall") {
      need(kw, v, 4, 5);
      const double t = v.size() == 5 ? v[4] : thickness_;
      if (t <= 0 || t > 5) fail("wall thickness must be in (0, 5] m, got " + num(t));
      add_wall({v[0], v[1]}, {v[2], v[3]}, t);
    } else if (kw == "walls" || kw == "loop") {
      const bool closed = kw == "loop";
      const std::vector<Pt> p = points(kw, v, closed ? 3 : 2);
      for (std::size_t i = 0; i + 1 < p.size(); ++i) add_wall(p[i], p[i + 1], thickness_);
      if (closed) add_wall(p.back(), p.front(), thickness_);
    } else if (kw == "box") {
      need(kw, v, 4, 5);
      if (v[2] <= 0 || v[3] <= 0) fail("box width and height must be positive");
      const double a = (v.size() == 5 ? v[4] : 0.0) * kPi / 180.0, c = std::cos(a), s = std::sin(a);
      std::vector<Pt> corners;
      for (const auto& [u, w] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        const double lx = 0.5 * u * v[2], ly = 0.5 * w * v[3];
        corners.push_back({v[0] + c * lx - s * ly, v[1] + s * lx + c * ly});
      }
      touched(raster_->fill_convex(corners));
    } else if (kw == "polygon") {
      touched(raster_->fill_polygon(points(kw, v, 3)));
    } else {
      --shapes_;
      fail("unknown statement " + quote_excerpt(kw) + " (expected grid, thickness, wall, walls, loop, box or polygon)");
    }
  }

  void grid(const std::vector<double>& v) {
    if (raster_) fail("'grid' must come before any shape, and only once");
    need("grid", v, 4, 5);
    const double res = v.size() == 5 ? v[4] : 0.05;
    if (res < 0.005 || res > 1.0) fail("grid cell size must be in [0.005, 1] m, got " + num(res));
    if (v[2] <= 0 || v[3] <= 0) fail("grid width and height must be positive");
    const double wc = std::round(v[2] / res), hc = std::round(v[3] / res);
    if (wc > kMaxMapSide || hc > kMaxMapSide)
      fail("grid of " + num(wc) + " x " + num(hc) + " cells is too large (max " +
           std::to_string(kMaxMapSide) + " a side)");
    geometry_ = {v[0], v[1], res, static_cast<int>(wc), static_cast<int>(hc)};
    ensure_raster();
  }

  std::string name_;
  int line_no_ = 0;
  int shapes_ = 0;
  double thickness_ = 0.05;
  GridGeometry geometry_{-5.0, -5.0, 0.05, 200, 200};
  std::unique_ptr<Rasteriser> raster_;
};

}  // namespace

World parse_world_file(const std::string& text, const std::string& name) { return Parser(name).parse(text); }

World load_world_file(const std::string& path) {
  TextLimits limits;  // a world file is a list of shapes
  limits.max_total_bytes = int64_t{64} << 20;
  try {
    return parse_world_file(read_text_file(path, limits), path);
  } catch (const TextInputError& e) {  // its message names the file (and line)
    throw WorldFileError(e.what());
  } catch (const std::bad_alloc&) {
    throw WorldFileError(path + ": out of memory reading it");
  }
}

}  // namespace botlab
