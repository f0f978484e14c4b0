#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "common/grid_traversal.hpp"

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

TEST(GridTraversalBresenham, DiagonalVisitsExactlyTheDiagonalCells) {
  const auto v = cells_of({2, 3}, {6, 7}, true);
  const std::vector<CellIndex> want{{2, 3}, {3, 4}, {4, 5}, {5, 6}, {6, 7}};
  EXPECT_EQ(v, want);
  const auto w = cells_of({6, 7}, {2, 3}, false);  // backwards, end excluded
  const std::vector<CellIndex> want_back{{6, 7}, {5, 6}, {4, 5}, {3, 4}};
  EXPECT_EQ(w, want_back);
}

TEST(GridTraversalBresenham, ShallowLineIsTheBresenhamLine) {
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

TEST(GridTraversalBresenham, SingleCellAndEarlyStop) {
  EXPECT_EQ(cells_of({4, 4}, {4, 4}, true).size(), 1u);
  EXPECT_EQ(cells_of({4, 4}, {4, 4}, false).size(), 0u);
  int n = 0;
  const int visited = bresenham({0, 0}, {10, 0}, true, [&](int, int) { return ++n < 3; });
  EXPECT_EQ(visited, 3);
}

TEST(GridTraversalBresenham, RandomLinesAreEightConnectedAndEndWhereAsked) {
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

namespace {
using Cells = std::vector<std::pair<int, int>>;

Cells segment_cells(const GridGeometry& geo, double ax, double ay, double bx, double by) {
  Cells out;
  for_each_cell_on_segment(geo, ax, ay, bx, by, [&](int x, int y) {
    out.push_back({x, y});
    return true;
  });
  return out;
}

GridGeometry unit_geometry() {
  GridGeometry g;
  g.meters_per_cell = 1.0;
  g.width = g.height = 10;
  return g;
}

struct RayCell {
  int x, y;
  double t;
};

std::vector<RayCell> ray_cells(double x0, double y0, double dx, double dy, double t_max, LatticeCorner corner) {
  std::vector<RayCell> out;
  auto visit = [&](int x, int y, double t) {
    if (t > t_max) return false;
    out.push_back({x, y, t});
    return true;
  };
  if (corner == LatticeCorner::kOneSide)
    traverse_ray<LatticeCorner::kOneSide>(x0, y0, dx, dy, visit);
  else
    traverse_ray<LatticeCorner::kBothSides>(x0, y0, dx, dy, visit);
  return out;
}
}  // namespace

TEST(GridTraversalSegment, AxisAlignedAndDiagonal) {
  const GridGeometry g = unit_geometry();
  EXPECT_EQ(segment_cells(g, 0.5, 0.5, 3.5, 0.5), (Cells{{0, 0}, {1, 0}, {2, 0}, {3, 0}}));
  EXPECT_EQ(segment_cells(g, 2.5, 3.5, 2.5, 1.5), (Cells{{2, 3}, {2, 2}, {2, 1}}));
  // Exactly through lattice corners: both side cells count.
  EXPECT_EQ(segment_cells(g, 0.5, 0.5, 2.5, 2.5), (Cells{{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 1}, {1, 2}, {2, 2}}));
  EXPECT_EQ(segment_cells(g, 1.5, 1.5, 1.5, 1.5), (Cells{{1, 1}}));
  EXPECT_EQ(segment_cells(g, 0.5, 0.5, 2.5, 1.5), (Cells{{0, 0}, {1, 0}, {1, 1}, {2, 1}}));
}

TEST(GridTraversalSegment, VisitsEveryCellADenseSamplingFinds) {
  const GridGeometry g = unit_geometry();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (int k = 0; k < 500; ++k) {
    const double ax = u(rng), ay = u(rng), bx = u(rng), by = u(rng);
    const Cells cells = segment_cells(g, ax, ay, bx, by);
    const std::set<std::pair<int, int>> set(cells.begin(), cells.end());
    ASSERT_EQ(set.size(), cells.size()) << "a cell visited twice";
    for (int i = 0; i <= 2000; ++i) {
      const double t = i / 2000.0;
      const std::pair<int, int> c{static_cast<int>(std::floor(ax + t * (bx - ax))),
                                  static_cast<int>(std::floor(ay + t * (by - ay)))};
      ASSERT_TRUE(set.count(c)) << "missed cell " << c.first << "," << c.second;
    }
    // Consecutive cells are neighbours (4-connected, except at exact corners).
    for (std::size_t i = 1; i < cells.size(); ++i)
      ASSERT_EQ(std::abs(cells[i].first - cells[i - 1].first) + std::abs(cells[i].second - cells[i - 1].second), 1);
  }
}

TEST(GridTraversalRay, EntryParametersOnAHandDrawnRay) {
  // From (0.5, 0.5) along (1, 0.5): x borders at t = 0.5, 1.5, 2.5; the y border y = 1 at t = 1.
  const auto v = ray_cells(0.5, 0.5, 1.0, 0.5, 2.6, LatticeCorner::kOneSide);
  ASSERT_EQ(v.size(), 5u);
  const int want[5][2] = {{0, 0}, {1, 0}, {1, 1}, {2, 1}, {3, 1}};
  const double want_t[5] = {0.0, 0.5, 1.0, 1.5, 2.5};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(v[i].x, want[i][0]);
    EXPECT_EQ(v[i].y, want[i][1]);
    EXPECT_DOUBLE_EQ(v[i].t, want_t[i]);
  }
  // Backwards along -x from inside cell 3: borders at x = 3, 2, 1.
  const auto b = ray_cells(3.25, 0.5, -1.0, 0.0, 2.0, LatticeCorner::kOneSide);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[2].x, 1);
  EXPECT_DOUBLE_EQ(b[1].t, 0.25);
  EXPECT_DOUBLE_EQ(b[2].t, 1.25);
}

TEST(GridTraversalRay, TheCornerRuleDecidesWhatAnExactCornerVisits) {
  // (0.5, 0.5) along (1, 1) meets the corner (1, 1) at t = 0.5.
  const auto one = ray_cells(0.5, 0.5, 1.0, 1.0, 1.2, LatticeCorner::kOneSide);
  ASSERT_EQ(one.size(), 3u);
  EXPECT_EQ(one[1].x, 0);  // a tie steps y first
  EXPECT_EQ(one[1].y, 1);
  EXPECT_EQ(one[2].x, 1);
  EXPECT_EQ(one[2].y, 1);
  const auto both = ray_cells(0.5, 0.5, 1.0, 1.0, 1.2, LatticeCorner::kBothSides);
  ASSERT_EQ(both.size(), 4u);  // (0,0), both sides (1,0) and (0,1), then the diagonal (1,1)
  EXPECT_EQ(both[1].x, 1);
  EXPECT_EQ(both[1].y, 0);
  EXPECT_EQ(both[2].x, 0);
  EXPECT_EQ(both[2].y, 1);
  EXPECT_EQ(both[3].x, 1);
  EXPECT_EQ(both[3].y, 1);
}

TEST(GridTraversalRay, RandomRaysVisitEachCellOnceInOrderAtItsEntry) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-20.0, 20.0), ang(-M_PI, M_PI);
  for (int k = 0; k < 300; ++k) {
    const double x0 = pos(rng), y0 = pos(rng), a = ang(rng), dx = std::cos(a), dy = std::sin(a);
    const auto v = ray_cells(x0, y0, dx, dy, 15.0, LatticeCorner::kOneSide);
    ASSERT_FALSE(v.empty());
    for (std::size_t i = 1; i < v.size(); ++i) {
      ASSERT_EQ(std::abs(v[i].x - v[i - 1].x) + std::abs(v[i].y - v[i - 1].y), 1) << "not 4-connected";
      ASSERT_GE(v[i].t, v[i - 1].t);
      // Just past its entry parameter the ray is inside the cell, just before it in the previous one.
      const double tin = v[i].t + 1e-7, tout = v[i].t - 1e-7;
      EXPECT_EQ(static_cast<int>(std::floor(x0 + tin * dx)), v[i].x);
      EXPECT_EQ(static_cast<int>(std::floor(y0 + tin * dy)), v[i].y);
      EXPECT_EQ(static_cast<int>(std::floor(x0 + tout * dx)), v[i - 1].x);
      EXPECT_EQ(static_cast<int>(std::floor(y0 + tout * dy)), v[i - 1].y);
    }
    // The cell at t = 15 is the last one.
    EXPECT_EQ(static_cast<int>(std::floor(x0 + 15.0 * dx)), v.back().x);
    EXPECT_EQ(static_cast<int>(std::floor(y0 + 15.0 * dy)), v.back().y);
  }
}

TEST(GridTraversalRay, StepBudgetsAndEarlyStop) {
  int n = 0;
  EXPECT_TRUE(traverse_cells<LatticeCorner::kOneSide>(0.5, 0.5, 1.0, 0.3, 2, 1, [&](int, int, double) {
    ++n;
    return true;
  }));
  EXPECT_EQ(n, 4);  // the start cell and 2 + 1 steps
  n = 0;
  EXPECT_FALSE(traverse_cells<LatticeCorner::kOneSide>(0.5, 0.5, 1.0, 0.0, 10, 0,
                                                       [&](int, int, double) { return ++n < 3; }));
  EXPECT_EQ(n, 3);
}
