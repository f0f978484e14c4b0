#include "common/nearest_cell.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace botlab;

namespace {
// A grid of w x h one-metre cells at the origin.
GridGeometry geometry(int w, int h) { return {.meters_per_cell = 1.0, .width = w, .height = h}; }
}  // namespace

TEST(NearestCell, NearestAcceptedCellWithRowMajorTies) {
  const GridGeometry g = geometry(9, 9);
  std::vector<uint8_t> ok(g.num_cells(), 0);
  ok[g.index(6, 4)] = ok[g.index(4, 6)] = ok[g.index(1, 1)] = 1;
  auto accept = [&](int x, int y) { return ok[g.index(x, y)] != 0; };
  CellIndex c{-1, -1};
  // From (4, 4): (6, 4) and (4, 6) are both 2 away; (6, 4) comes first in row-major order.
  ASSERT_TRUE(nearest_cell(g, CellIndex{4, 4}, 3, accept, &c));
  EXPECT_EQ(c, (CellIndex{6, 4}));
  ASSERT_TRUE(nearest_cell(g, CellIndex{4, 4}, 3, accept, &c, NearestTie::kLast));
  EXPECT_EQ(c, (CellIndex{4, 6}));
  // From (1, 4): (1, 1) is 3 away, nearer than (4, 6) (sqrt 13) and (6, 4) (5).
  ASSERT_TRUE(nearest_cell(g, CellIndex{1, 4}, 5, accept, &c));
  EXPECT_EQ(c, (CellIndex{1, 1}));
  // The radius bounds the distance, inclusive.
  EXPECT_TRUE(nearest_cell(g, CellIndex{4, 4}, 2, accept, &c));
  CellIndex untouched{7, 7};
  EXPECT_FALSE(nearest_cell(g, CellIndex{4, 4}, 1.99, accept, &untouched));
  EXPECT_EQ(untouched, (CellIndex{7, 7}));
  // A point off the lattice: (5.9, 5.0) is nearer the centre of (6, 4) = (6.5, 4.5) than of (4, 6).
  ASSERT_TRUE(nearest_cell(g, 5.9, 5.0, 3.0, accept, &c));
  EXPECT_EQ(c, (CellIndex{6, 4}));
}

TEST(NearestCell, StartOutsideTheGridAndNoCandidate) {
  const GridGeometry g = geometry(5, 5);
  CellIndex c;
  EXPECT_TRUE(nearest_cell(g, CellIndex{-2, 2}, 2, [](int, int) { return true; }, &c));
  EXPECT_EQ(c, (CellIndex{0, 2}));
  EXPECT_FALSE(nearest_cell(g, CellIndex{-5, 2}, 2, [](int, int) { return true; }, &c));
  EXPECT_FALSE(nearest_cell(g, CellIndex{2, 2}, 10, [](int, int) { return false; }, &c));
  EXPECT_FALSE(nearest_cell(g, CellIndex{2, 2}, -1, [](int, int) { return true; }, &c));
}

TEST(NearestCell, SeededRandomGridsMatchAnExhaustiveSearch) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-3.0, 23.0), rad(0.0, 8.0);
  const GridGeometry g = geometry(20, 15);
  for (int k = 0; k < 300; ++k) {
    std::vector<uint8_t> ok(g.num_cells());
    for (auto& v : ok) v = rng() % 10 == 0;
    // Half the points on the lattice of cell centres, where ties are common.
    const bool on_lattice = k % 2 == 0;
    const double gx = on_lattice ? std::floor(u(rng)) + 0.5 : u(rng);
    const double gy = on_lattice ? std::floor(u(rng)) + 0.5 : u(rng);
    const double r = on_lattice ? std::floor(rad(rng)) : rad(rng);
    const NearestTie tie = (k / 2) % 2 == 0 ? NearestTie::kFirst : NearestTie::kLast;
    int calls = 0;
    CellIndex got{-9, -9};
    const bool found = nearest_cell(g, gx, gy, r, [&](int x, int y) {
      ++calls;
      EXPECT_TRUE(g.contains(x, y));
      return ok[g.index(x, y)] != 0;
    }, &got, tie);
    // Every cell, nearest first, ties in row-major order (first or last).
    double best = r * r;
    bool want_found = false;
    CellIndex want{};
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const double d2 = (x + 0.5 - gx) * (x + 0.5 - gx) + (y + 0.5 - gy) * (y + 0.5 - gy);
        if (!ok[g.index(x, y)] || d2 > best) continue;
        if (want_found && d2 == best && tie == NearestTie::kFirst) continue;
        best = d2, want = {x, y}, want_found = true;
      }
    ASSERT_EQ(found, want_found) << k;
    if (found) {
      ASSERT_EQ(got, want) << k;
    }
    EXPECT_LE(calls, static_cast<int>(g.num_cells()));
  }
}
