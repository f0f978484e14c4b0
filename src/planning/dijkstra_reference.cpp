#include "planning/dijkstra_reference.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "planning/obstacle_distance_grid.hpp"

namespace botlab {

std::vector<uint8_t> brute_force_traversable(const OccupancyGrid& grid, double robot_radius_m, bool unknown_is_blocked,
                                             int occupied_threshold) {
  const GridGeometry& geo = grid.geometry();
  auto obstacle = [&](int x, int y) {
    const int8_t v = grid(x, y);
    return v > occupied_threshold || (unknown_is_blocked && v == 0);
  };
  const int reach = static_cast<int>(std::ceil(robot_radius_m / geo.meters_per_cell)) + 1;
  std::vector<uint8_t> out(geo.num_cells(), 0);
  for (int y = 0; y < geo.height; ++y) {
    for (int x = 0; x < geo.width; ++x) {
      bool ok = !obstacle(x, y);
      for (int oy = std::max(0, y - reach); ok && oy <= std::min(geo.height - 1, y + reach); ++oy) {
        for (int ox = std::max(0, x - reach); ok && ox <= std::min(geo.width - 1, x + reach); ++ox) {
          if (obstacle(ox, oy) && !is_clear(std::hypot(ox - x, oy - y) * geo.meters_per_cell, robot_radius_m)) ok = false;
        }
      }
      out[geo.index(x, y)] = ok ? 1 : 0;
    }
  }
  return out;
}

double dijkstra_shortest_length(const std::vector<uint8_t>& traversable, const GridGeometry& geo, CellIndex s,
                                CellIndex t) {
  if (!geo.contains(s) || !geo.contains(t) || !traversable[geo.index(s)] || !traversable[geo.index(t)]) return -1.0;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(geo.num_cells(), inf);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[geo.index(s)] = 0.0;
  open.push({0.0, geo.index(s)});
  auto free_at = [&](int x, int y) { return geo.contains(x, y) && traversable[geo.index(x, y)] != 0; };
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    const CellIndex c = geo.cell_of_index(i);
    if (c == t) return d;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !free_at(c.x + dx, c.y + dy)) continue;
        if (dx != 0 && dy != 0 && (!free_at(c.x + dx, c.y) || !free_at(c.x, c.y + dy))) continue;
        const double nd = d + geo.meters_per_cell * ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
        const std::size_t n = geo.index(c.x + dx, c.y + dy);
        if (nd < dist[n]) {
          dist[n] = nd;
          open.push({nd, n});
        }
      }
    }
  }
  return -1.0;
}

}  // namespace botlab
