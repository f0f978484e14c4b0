#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "slam/ray_cast.hpp"

using namespace botlab;

namespace {
std::vector<CellIndex> cells_of(CellIndex a, CellIndex b, bool include_end) {
  std::vector<CellIndex> v;
  bresenham(a, b, include_end, [&](int x, int y) {
    v.push_back({x, y});
    return true;
  });
  return v;
}
}  // namespace

TEST(RayCast, DiagonalVisitsExactlyTheDiagonalCells) {
  const auto v = cells_of({2, 3}, {6, 7}, true);
  const std::vector<CellIndex> want{{2, 3}, {3, 4}, {4, 5}, {5, 6}, {6, 7}};
  EXPECT_EQ(v, want);
  const auto w = cells_of({6, 7}, {2, 3}, false);  // backwards, end excluded
  const std::vector<CellIndex> want_back{{6, 7}, {5, 6}, {4, 5}, {3, 4}};
  EXPECT_EQ(w, want_back);
}

TEST(RayCast, ShallowLineIsTheBresenhamLine) {
  // 0 <= slope <= 1: one cell per column, y steps where the true line crosses a half cell.
  const auto v = cells_of({0, 0}, {5, 2}, true);
  const std::vector<CellIndex> want{{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}, {5, 2}};
  EXPECT_EQ(v, want);
  const auto steep = cells_of({0, 0}, {-2, -5}, true);  // the same line mirrored and transposed
  ASSERT_EQ(steep.size(), 6u);
  for (std::size_t i = 0; i < steep.size(); ++i) {
    EXPECT_EQ(steep[i].y, -want[i].x);
    EXPECT_EQ(steep[i].x, -want[i].y);
  }
}

TEST(RayCast, SingleCellAndEarlyStop) {
  EXPECT_EQ(cells_of({4, 4}, {4, 4}, true).size(), 1u);
  EXPECT_EQ(cells_of({4, 4}, {4, 4}, false).size(), 0u);
  int n = 0;
  const int visited = bresenham({0, 0}, {10, 0}, true, [&](int, int) { return ++n < 3; });
  EXPECT_EQ(visited, 3);
}

TEST(RayCast, RandomLinesAreEightConnectedAndEndWhereAsked) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> d(-50, 50);
  for (int k = 0; k < 500; ++k) {
    const CellIndex a{d(rng), d(rng)}, b{d(rng), d(rng)};
    const auto v = cells_of(a, b, true);
    ASSERT_EQ(static_cast<int>(v.size()), std::max(std::abs(b.x - a.x), std::abs(b.y - a.y)) + 1);
    EXPECT_EQ(v.front(), a);
    EXPECT_EQ(v.back(), b);
    for (std::size_t i = 1; i < v.size(); ++i) {
      EXPECT_LE(std::abs(v[i].x - v[i - 1].x), 1);
      EXPECT_LE(std::abs(v[i].y - v[i - 1].y), 1);
      EXPECT_NE(v[i], v[i - 1]);
    }
  }
}
