#include <gtest/gtest.h>

#include "slam/mapping.hpp"

using namespace botlab;

namespace {
// A 20 x 20 grid of 0.1 m cells with its corner at the world origin.
OccupancyGrid small_grid() { return OccupancyGrid(GridGeometry{0.0, 0.0, 0.1, 20, 20}); }

// Hand-checkable steps: +3 per hit, -1 per miss, the hit marked at the measured end point.
MappingParams unit_params() {
  MappingParams p;
  p.hit_odds = 3;
  p.miss_odds = 1;
  p.hit_depth_m = 0.0f;
  return p;
}

// A scan of beams at the given clockwise angles and ranges, all at one time (no motion).
LaserScan scan_of(std::vector<float> thetas, std::vector<float> ranges, int64_t t0 = 0, int64_t t1 = 0) {
  LaserScan s;
  s.utime = t0;
  s.thetas = std::move(thetas);
  s.ranges = std::move(ranges);
  const std::size_t n = s.ranges.size();
  for (std::size_t i = 0; i < n; ++i) s.times.push_back(n > 1 ? t0 + (t1 - t0) * static_cast<int64_t>(i) / (n - 1) : t0);
  return s;
}
}  // namespace

TEST(Mapping, BeamClearsItsPathAndMarksItsEnd) {
  OccupancyGrid g = small_grid();
  Mapper m(unit_params());
  const Pose2D p{0.55, 0.55, 0.0};  // centre of cell (5, 5), facing +x
  const MappingStats st = m.update(scan_of({0.0f}, {0.5f}), p, p, &g);
  EXPECT_EQ(st.hits, 1);
  for (int x = 5; x < 10; ++x) EXPECT_EQ(g(x, 5), -1) << x;
  EXPECT_EQ(g(10, 5), 3);
  EXPECT_EQ(g(11, 5), 0);
  EXPECT_EQ(g(5, 6), 0);
}

TEST(Mapping, DiagonalBeamUpdatesTheBresenhamCells) {
  OccupancyGrid g = small_grid();
  Mapper m(unit_params());
  // Clockwise convention: theta = -pi/4 points 45 degrees counter-clockwise of the heading.
  const Pose2D p{0.25, 0.25, 0.0};
  m.update(scan_of({static_cast<float>(-kPi / 4)}, {static_cast<float>(0.4 * std::sqrt(2.0))}), p, p, &g);
  for (int i = 2; i < 6; ++i) EXPECT_EQ(g(i, i), -1) << i;
  EXPECT_EQ(g(6, 6), 3);
  int touched = 0;
  for (auto v : g.cells()) touched += v != 0;
  EXPECT_EQ(touched, 5);
}

TEST(Mapping, SaturatesWithoutWrapping) {
  OccupancyGrid g = small_grid();
  MappingParams mp = unit_params();
  mp.hit_odds = 100;
  mp.miss_odds = 100;
  Mapper m(mp);
  const Pose2D p{0.55, 0.55, 0.0};
  for (int k = 0; k < 3; ++k) m.update(scan_of({0.0f}, {0.5f}), p, p, &g);
  EXPECT_EQ(g(10, 5), 127);
  EXPECT_EQ(g(7, 5), -127);
}

TEST(Mapping, MaxRangeAndNoReturnBeamsClearButMarkNothing) {
  MappingParams mp = unit_params();
  mp.max_range_m = 0.8f;
  const Pose2D p{0.55, 0.55, 0.0};
  {
    OccupancyGrid g = small_grid();
    Mapper m(mp);
    const MappingStats st = m.update(scan_of({0.0f}, {1.2f}), p, p, &g);  // longer than max range
    EXPECT_EQ(st.hits, 0);
    for (int x = 5; x <= 13; ++x) EXPECT_EQ(g(x, 5), -1) << x;  // cleared along 0.8 m, end cell included
    EXPECT_EQ(g(14, 5), 0);
    EXPECT_EQ(g(17, 5), 0);
  }
  {
    mp.clear_no_return = true;
    OccupancyGrid g = small_grid();
    Mapper m(mp);
    m.update(scan_of({0.0f}, {0.0f}), p, p, &g);  // no return
    EXPECT_EQ(g(13, 5), -1);
    EXPECT_EQ(g(14, 5), 0);
  }
  {
    mp.clear_no_return = false;
    OccupancyGrid g = small_grid();
    Mapper m(mp);
    EXPECT_EQ(m.update(scan_of({0.0f}, {0.0f}), p, p, &g).beams, 0);
    for (auto v : g.cells()) EXPECT_EQ(v, 0);
  }
}

TEST(Mapping, EachCellOnceAScanAndHitsWinOverMisses) {
  OccupancyGrid g = small_grid();
  Mapper m(unit_params());
  const Pose2D p{0.55, 0.55, 0.0};
  // Two beams ending in the same cell, and a third passing through the first one's end cell
  // (cell (8, 5) at 0.3 m is an end; the 0.6 m beam passes it).
  m.update(scan_of({0.0f, 0.0f, 0.0f}, {0.31f, 0.32f, 0.6f}), p, p, &g);
  EXPECT_EQ(g(8, 5), 3);   // one hit, no miss
  EXPECT_EQ(g(6, 5), -1);  // passed three times, updated once
  EXPECT_EQ(g(11, 5), 3);
  m.update(scan_of({0.0f}, {0.6f}), p, p, &g);  // next scan: the cell is passed again
  EXPECT_EQ(g(8, 5), 2);
  EXPECT_EQ(g(6, 5), -2);
}

TEST(Mapping, BeamsStartFromTheMovingScanOrigins) {
  // The robot drives +y from (0.55, 0.25) to (0.55, 1.25) during the scan; the first beam (at the
  // start) and the last (at the end) both point +x with range 0.5 m: their end cells differ in y.
  OccupancyGrid g = small_grid();
  Mapper m(unit_params());
  m.update(scan_of({0.0f, 0.0f}, {0.5f, 0.5f}, 0, 200000), {0.55, 0.25, 0.0}, {0.55, 1.25, 0.0}, &g);
  EXPECT_EQ(g(10, 2), 3);
  EXPECT_EQ(g(10, 12), 3);
  EXPECT_EQ(g(10, 7), 0);
}

TEST(Mapping, ClipsAtTheGridEdgeAndCounts) {
  OccupancyGrid g = small_grid();
  Mapper m(unit_params());
  const Pose2D p{1.75, 0.55, 0.0};
  const MappingStats st = m.update(scan_of({0.0f}, {1.0f}), p, p, &g);  // ends at x = 2.75 m, outside
  EXPECT_EQ(st.hits_outside, 1);
  EXPECT_EQ(g(19, 5), -1);
  const MappingStats st2 = m.update(scan_of({0.0f}, {1.0f}), {-3.0, 0.55, 0.0}, {-3.0, 0.55, 0.0}, &g);
  EXPECT_EQ(st2.origins_outside, 1);
}

TEST(Mapping, StrideUsesEveryNthBeam) {
  OccupancyGrid g = small_grid();
  MappingParams mp = unit_params();
  mp.ray_stride = 2;
  Mapper m(mp);
  const Pose2D p{1.05, 1.05, 0.0};
  const float q = static_cast<float>(kPi / 2);
  const MappingStats st = m.update(scan_of({0.0f, q, 2 * q, 3 * q}, {0.5f, 0.5f, 0.5f, 0.5f}), p, p, &g);
  EXPECT_EQ(st.beams, 2);
  EXPECT_EQ(g(15, 10), 3);  // theta 0
  EXPECT_EQ(g(5, 10), 3);   // theta pi
  EXPECT_EQ(g(10, 5), 0);   // theta pi/2 (skipped)
}

TEST(Mapping, HitsAreMarkedBehindTheMeasuredSurface) {
  // A wall surface on a cell boundary (x = 1.0 m): end points scattered a little on either side.
  MappingParams mp = unit_params();
  const Pose2D p{0.55, 0.55, 0.0};
  for (float depth : {0.0f, 0.05f}) {
    mp.hit_depth_m = depth;
    OccupancyGrid g = small_grid();
    Mapper m(mp);
    m.update(scan_of({0.0f}, {0.44f}), p, p, &g);  // 0.01 m short of the surface
    EXPECT_EQ(g(9, 5), depth == 0.0f ? 3 : -1);
    EXPECT_EQ(g(10, 5), depth == 0.0f ? 0 : 3);
  }
  // The defaults mark half a 5 cm cell behind, and no-returns do not clear.
  EXPECT_FLOAT_EQ(MappingParams{}.hit_depth_m, 0.025f);
  EXPECT_FALSE(MappingParams{}.clear_no_return);
}
