#include "slam/map_metrics.hpp"

#include <cmath>

#include "common/grid_components.hpp"
#include "common/nearest_cell.hpp"

namespace botlab {
namespace {

// For each column (row) of `ref`, the column (row) of `other` containing its centre, or -1 outside.
struct CellLookup {
  std::vector<int> xs, ys;
  CellLookup(const GridGeometry& ref, const GridGeometry& other) : xs(ref.width), ys(ref.height) {
    for (int x = 0; x < ref.width; ++x) {
      const int ox = static_cast<int>(std::floor(other.world_to_grid_x(ref.cell_center_x(x))));
      xs[x] = ox >= 0 && ox < other.width ? ox : -1;
    }
    for (int y = 0; y < ref.height; ++y) {
      const int oy = static_cast<int>(std::floor(other.world_to_grid_y(ref.cell_center_y(y))));
      ys[y] = oy >= 0 && oy < other.height ? oy : -1;
    }
  }
  // log-odds of `other` at the centre of ref's cell (x, y); 0 (unknown) outside.
  int8_t value(const OccupancyGrid& other, int x, int y) const {
    return xs[x] < 0 || ys[y] < 0 ? 0 : other(xs[x], ys[y]);
  }
};

}  // namespace

double map_correlation(const OccupancyGrid& map, const OccupancyGrid& reference, int64_t* known_in_both) {
  const CellLookup look(reference.geometry(), map.geometry());
  // Sums over the common cells: n, sum a, sum b, sum ab (a, b in {0, 1}, so a^2 = a).
  int64_t n = 0, sa = 0, sb = 0, sab = 0;
  for (int y = 0; y < reference.height(); ++y) {
    for (int x = 0; x < reference.width(); ++x) {
      const int8_t r = reference(x, y);
      const int8_t m = look.value(map, x, y);
      if (r == 0 || m == 0) continue;
      const int a = m > 0, b = r > 0;
      ++n;
      sa += a;
      sb += b;
      sab += a * b;
    }
  }
  if (known_in_both) *known_in_both = n;
  if (n == 0) return 0.0;
  const double N = static_cast<double>(n);
  const double mean = static_cast<double>(sa + sb) / (2.0 * N);
  // Expanded sums: sum (a-m)(b-m) = sab - m(sa+sb) + N m^2; sum (a-m)^2 = sa - 2 m sa + N m^2.
  const double cov = sab - mean * (sa + sb) + N * mean * mean;
  const double va = sa - 2.0 * mean * sa + N * mean * mean;
  const double vb = sb - 2.0 * mean * sb + N * mean * mean;
  const double den = std::sqrt(va * vb);
  if (den <= 1e-12) return (sa == sb && sab == sa) ? 1.0 : 0.0;
  return cov / den;
}

std::vector<uint8_t> reachable_free_cells(const OccupancyGrid& truth, const MapCompareParams& p) {
  const GridGeometry& g = truth.geometry();
  std::vector<uint8_t> mask(truth.num_cells(), 0);
  // The seed: the free cell nearest to the start within the search radius.
  const CellIndex s = g.world_to_cell(p.start_x, p.start_y);
  const int r = static_cast<int>(std::ceil(p.start_search_radius_m / g.meters_per_cell));
  const auto is_free = [&truth](int x, int y) { return truth.is_free(x, y); };
  CellIndex seed{};
  if (!nearest_cell(g, s, r, is_free, &seed)) return mask;
  // The free cells 4-connected to it.
  std::vector<int32_t> label;
  label_components(g, Connectivity::kFour, is_free, &label);
  const int32_t region = label[g.index(seed)];
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = label[i] == region ? 1 : 0;
  return mask;
}

double coverage(const OccupancyGrid& map, const OccupancyGrid& truth, const MapCompareParams& params,
                int64_t* reachable, int64_t* known_free) {
  const std::vector<uint8_t> mask = reachable_free_cells(truth, params);
  const CellLookup look(truth.geometry(), map.geometry());
  int64_t n = 0, k = 0;
  for (int y = 0; y < truth.height(); ++y) {
    for (int x = 0; x < truth.width(); ++x) {
      if (!mask[truth.geometry().index(x, y)]) continue;
      ++n;
      k += look.value(map, x, y) < 0;
    }
  }
  if (reachable) *reachable = n;
  if (known_free) *known_free = k;
  return n > 0 ? static_cast<double>(k) / static_cast<double>(n) : 0.0;
}

MapComparison compare_maps(const OccupancyGrid& map, const OccupancyGrid& truth, const MapCompareParams& params) {
  MapComparison c;
  c.correlation = map_correlation(map, truth, &c.known_in_both);
  const CellLookup look(truth.geometry(), map.geometry());
  for (int y = 0; y < truth.height(); ++y) {
    for (int x = 0; x < truth.width(); ++x) {
      const int8_t r = truth(x, y), m = look.value(map, x, y);
      if (r != 0 && m != 0 && ((r > 0) != (m > 0))) ++c.disagreeing;
    }
  }
  c.disagreement_share =
      c.known_in_both > 0 ? static_cast<double>(c.disagreeing) / static_cast<double>(c.known_in_both) : 0.0;
  c.coverage = coverage(map, truth, params, &c.reachable_free, &c.reachable_known_free);
  c.start_found = c.reachable_free > 0;
  return c;
}

}  // namespace botlab
