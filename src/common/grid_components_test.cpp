#include "common/grid_components.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

using namespace botlab;

namespace {

// A grid of w x h one-metre cells at the origin.
GridGeometry geometry(int w, int h) { return {.meters_per_cell = 1.0, .width = w, .height = h}; }

// Rows drawn top (highest y) first; '#' marks a member cell.
std::vector<uint8_t> cells_from_rows(const std::vector<std::string>& rows, GridGeometry* g) {
  *g = geometry(static_cast<int>(rows[0].size()), static_cast<int>(rows.size()));
  std::vector<uint8_t> m(g->num_cells(), 0);
  for (int y = 0; y < g->height; ++y)
    for (int x = 0; x < g->width; ++x) m[g->index(x, y)] = rows[g->height - 1 - y][x] == '#';
  return m;
}

// A reference: breadth-first flood from every unlabelled member in row-major order.
std::vector<int32_t> flood_labels(const GridGeometry& g, const std::vector<uint8_t>& m, bool eight) {
  std::vector<int32_t> label(m.size(), -1);
  int32_t next = 0;
  for (std::size_t s = 0; s < m.size(); ++s) {
    if (!m[s] || label[s] >= 0) continue;
    std::vector<std::size_t> queue{s};
    label[s] = next;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const CellIndex c = g.cell_of_index(queue[head]);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0) || (!eight && dx != 0 && dy != 0)) continue;
          const int x = c.x + dx, y = c.y + dy;
          if (!g.contains(x, y) || !m[g.index(x, y)] || label[g.index(x, y)] >= 0) continue;
          label[g.index(x, y)] = next;
          queue.push_back(g.index(x, y));
        }
    }
    ++next;
  }
  return label;
}

}  // namespace

TEST(GridComponents, FourAndEightConnectivityOnAHandDrawnGrid) {
  GridGeometry g;
  const auto m = cells_from_rows({"#..#",
                                  ".#.#",
                                  "#...",
                                  "##.#"},
                                 &g);
  auto member = [&](int x, int y) { return m[g.index(x, y)] != 0; };
  std::vector<int32_t> label;
  std::vector<int> sizes;
  // 4-connected: {(0,0),(1,0),(0,1)}, {(3,0)}, {(1,2)}, {(3,2),(3,3)}, {(0,3)}, numbered by first cell.
  EXPECT_EQ(label_components(g, Connectivity::kFour, member, &label, &sizes), 5);
  EXPECT_EQ(sizes, (std::vector<int>{3, 1, 1, 2, 1}));
  EXPECT_EQ(label[g.index(0, 0)], 0);
  EXPECT_EQ(label[g.index(0, 1)], 0);
  EXPECT_EQ(label[g.index(3, 0)], 1);
  EXPECT_EQ(label[g.index(1, 2)], 2);
  EXPECT_EQ(label[g.index(3, 3)], 3);
  EXPECT_EQ(label[g.index(0, 3)], 4);
  EXPECT_EQ(label[g.index(2, 2)], -1);
  // 8-connected: (1,2) joins the first group through (0,1) and (0,3); (3,0) stays alone.
  EXPECT_EQ(label_components(g, Connectivity::kEight, member, &label, &sizes), 3);
  EXPECT_EQ(sizes, (std::vector<int>{5, 1, 2}));
  EXPECT_EQ(label[g.index(0, 3)], 0);
  EXPECT_EQ(label[g.index(3, 2)], 2);
}

TEST(GridComponents, EmptyAndFullGrids) {
  const GridGeometry g = geometry(7, 5);
  std::vector<int32_t> label;
  std::vector<int> sizes;
  EXPECT_EQ(label_components(g, Connectivity::kEight, [](int, int) { return false; }, &label, &sizes), 0);
  EXPECT_TRUE(sizes.empty());
  EXPECT_EQ(label, std::vector<int32_t>(35, -1));
  EXPECT_EQ(label_components(g, Connectivity::kFour, [](int, int) { return true; }, &label, &sizes), 1);
  EXPECT_EQ(sizes, std::vector<int>{35});
}

TEST(GridComponents, SeededRandomGridsMatchAFlood) {
  std::mt19937 rng(5);
  for (int k = 0; k < 200; ++k) {
    const GridGeometry g = geometry(1 + static_cast<int>(rng() % 40), 1 + static_cast<int>(rng() % 30));
    const double density = 0.3 + 0.4 * (rng() % 100) / 100.0;  // around the percolation thresholds
    std::vector<uint8_t> m(g.num_cells());
    for (auto& c : m) c = (rng() % 1000) < density * 1000 ? 1 : 0;
    for (const bool eight : {false, true}) {
      std::vector<int32_t> label;
      std::vector<int> sizes;
      const int n = label_components(
          g, eight ? Connectivity::kEight : Connectivity::kFour, [&](int x, int y) { return m[g.index(x, y)] != 0; },
          &label, &sizes);
      const std::vector<int32_t> want = flood_labels(g, m, eight);
      ASSERT_EQ(label, want) << "grid " << k << (eight ? " 8" : " 4") << "-connected";
      ASSERT_EQ(static_cast<int>(sizes.size()), n);
      std::vector<int> count(n, 0);
      for (int32_t l : want)
        if (l >= 0) ++count[l];
      ASSERT_EQ(sizes, count);
    }
  }
}
