// The growing map: OccupancyGrid::grow_to_include, the mapper's growth (MappingParams::grow_block_m),
// SlamSystem's growing default and SLAM_MAP's size budget.
#include <gtest/gtest.h>

#include <cmath>

#include "slam/map_metrics.hpp"
#include "slam/mapping.hpp"
#include "slam/slam_system.hpp"

using namespace botlab;

namespace {

// A scan of beams at the given clockwise angles and ranges, all at one time (no motion).
LaserScan scan_of(std::vector<float> thetas, std::vector<float> ranges) {
  LaserScan s;
  s.thetas = std::move(thetas);
  s.ranges = std::move(ranges);
  s.times.assign(s.ranges.size(), 0);
  return s;
}

// n beams evenly around the robot, all at range r, times spanning [t, t + span].
ScanMessage ring_scan(int64_t t, int64_t span, int n, float r) {
  ScanMessage m;
  m.utime = t;
  m.num_ranges = n;
  for (int i = 0; i < n; ++i) {
    m.ranges.push_back(r);
    m.thetas.push_back(static_cast<float>(2 * kPi * i / n));
    m.times.push_back(t + span * i / (n - 1));
    m.intensities.push_back(0);
  }
  return m;
}

TimedPose pose_at(int64_t t, double x, double y) { return {t, {x, y, 0.0}}; }

}  // namespace

TEST(GridGrowth, GrowsByWholeBlocksAndKeepsEveryCellsWorldPosition) {
  OccupancyGrid g(GridGeometry{-1.0, -1.0, 0.1, 20, 20});
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) g(x, y) = static_cast<int8_t>((x * 7 + y * 3) % 200 - 100);
  const OccupancyGrid before = g;
  // 0.35 m past the left edge and 1.25 m past the top: one 0.5 m block on the left, three on top.
  ASSERT_TRUE(g.grow_to_include(-1.35, 0.0, 0.5, 2.25, 5, 1u << 20));
  EXPECT_NEAR(g.geometry().origin_x, -1.5, 1e-12);
  EXPECT_NEAR(g.geometry().origin_y, -1.0, 1e-12);
  EXPECT_EQ(g.width(), 25);
  EXPECT_EQ(g.height(), 35);
  for (int y = 0; y < before.height(); ++y) {
    for (int x = 0; x < before.width(); ++x) {
      const GridGeometry& b = before.geometry();
      const CellIndex c = g.geometry().world_to_cell(b.cell_center_x(x), b.cell_center_y(y));
      ASSERT_EQ(g(c.x, c.y), before(x, y)) << x << "," << y;
    }
  }
  int new_known = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) new_known += g(x, y) != 0;
  int old_known = 0;
  for (int8_t v : before.cells()) old_known += v != 0;
  EXPECT_EQ(new_known, old_known);  // the added cells are unknown
  // A box already inside: no growth.
  EXPECT_FALSE(g.grow_to_include(-1.0, -0.5, 0.4, 1.0, 5, 1u << 20));
  // The metrics compare cells by world position: the grown map scores as the original does, both ways.
  const MapComparison grown_vs = compare_maps(g, before), same = compare_maps(before, before);
  EXPECT_DOUBLE_EQ(grown_vs.correlation, same.correlation);
  EXPECT_EQ(grown_vs.known_in_both, same.known_in_both);
  EXPECT_DOUBLE_EQ(grown_vs.coverage, same.coverage);
  EXPECT_DOUBLE_EQ(map_correlation(before, g), same.correlation);
}

TEST(GridGrowth, AnEmptyGridSnapsToTheBlockLatticeAndHugeOrNonFiniteBoxesAreRefused) {
  OccupancyGrid g(GridGeometry{0.0, 0.0, 0.05, 0, 0});
  ASSERT_TRUE(g.grow_to_include(-2.5, -2.5, 2.5, 2.5, 100, 1u << 20));  // 5 m blocks
  EXPECT_NEAR(g.geometry().origin_x, -5.0, 1e-12);
  EXPECT_NEAR(g.geometry().origin_y, -5.0, 1e-12);
  EXPECT_EQ(g.width(), 200);
  EXPECT_EQ(g.height(), 200);  // botlab's 10 m x 10 m for a start at the origin
  const OccupancyGrid kept = g;
  EXPECT_FALSE(g.grow_to_include(-1e6, 0, 0, 0, 100, 1u << 20));  // beyond max_cells
  EXPECT_FALSE(g.grow_to_include(std::nan(""), 0, 0, 0, 100, 1u << 20));
  EXPECT_FALSE(g.grow_to_include(0, 0, INFINITY, 0, 100, 1u << 20));
  EXPECT_EQ(g, kept);
  // Growing far and back: the origin stays on the cell lattice (no drift over many growths).
  for (int k = 1; k <= 40; ++k) ASSERT_TRUE(g.grow_to_include(-5.0 - 5.0 * k + 0.01, 0, 0, 0, 100, 1u << 24));
  EXPECT_NEAR(g.geometry().origin_x, -205.0, 1e-9);
  EXPECT_EQ(g.geometry().world_to_cell(0.025, 0.025), (CellIndex{4100, 100}));
}

TEST(MapperGrowth, AGrowingGridKeepsEveryHitAClippedOneCountsThemOutside) {
  MappingParams p;
  p.hit_depth_m = 0.0f;
  // Four beams from (0.55, 0.55) (thetas clockwise): +x 3 m, +y 0.5 m, -x 2 m, and a 7 m beam at 45 degrees
  // (beyond max range: it clears 5 m and marks nothing).
  const float quarter = static_cast<float>(kPi / 4);
  const LaserScan scan = scan_of({0.0f, -2 * quarter, 4 * quarter, -quarter}, {3.0f, 0.5f, 2.0f, 7.0f});
  const Pose2D pose{0.55, 0.55, 0.0};

  OccupancyGrid clipped(GridGeometry{0.0, 0.0, 0.1, 20, 20});
  Mapper fixed(p);
  const MappingStats a = fixed.update(scan, pose, pose, &clipped);
  EXPECT_EQ(a.hits, 1);
  EXPECT_EQ(a.hits_outside, 2);
  EXPECT_FALSE(a.grew);
  EXPECT_EQ(clipped.width(), 20);

  p.grow_block_m = 1.0;
  OccupancyGrid grown(GridGeometry{0.0, 0.0, 0.1, 20, 20});
  Mapper growing(p);
  const MappingStats b = growing.update(scan, pose, pose, &grown);
  EXPECT_TRUE(b.grew);
  EXPECT_FALSE(b.growth_refused);
  EXPECT_EQ(b.hits, 3);
  EXPECT_EQ(b.hits_outside, 0);
  const GridGeometry& g = grown.geometry();
  // Whole 1 m blocks: x from -2 (the 2 m beam ends at -1.45) to 5 and y up to 5 (the clearing ends at 4.09).
  EXPECT_NEAR(g.origin_x, -2.0, 1e-12);
  EXPECT_NEAR(g.origin_y, 0.0, 1e-12);
  EXPECT_EQ(g.width, 70);
  EXPECT_EQ(g.height, 50);
  const CellIndex cleared = g.world_to_cell(0.55 + 3.4, 0.55 + 3.4);
  EXPECT_LT(grown(cleared.x, cleared.y), 0);
  const CellIndex far_hit = g.world_to_cell(3.55, 0.55), back_hit = g.world_to_cell(-1.45, 0.55);
  EXPECT_GT(grown(far_hit.x, far_hit.y), 0);
  EXPECT_GT(grown(back_hit.x, back_hit.y), 0);
  // The cells both grids hold agree (growth moved nothing).
  for (int y = 0; y < clipped.height(); ++y)
    for (int x = 0; x < clipped.width(); ++x) {
      const CellIndex c = g.world_to_cell(clipped.geometry().cell_center_x(x), clipped.geometry().cell_center_y(y));
      ASSERT_EQ(grown(c.x, c.y), clipped(x, y)) << x << "," << y;
    }
}

TEST(SlamSystemGrowth, MappingOnlyGrowsAroundTheFirstPoseAndAnExplicitFixedMapClips) {
  // Mapping-only from given poses along a 30 m drive starting at (100, 50): scans of 2 m rings.
  const auto run = [](bool grows, std::vector<GridGeometry>* maps) {
    SlamParams p;
    p.mode = SlamMode::kMappingOnly;
    p.map_grows = grows;
    p.map_publish_cells_per_scan = 0;
    SlamOutputs out;
    out.map = [maps](const OccupancyGrid& m, int64_t, int64_t) { maps->push_back(m.geometry()); };
    SlamSystem s(p, out);
    for (int k = 0; k <= 60; ++k) {
      const int64_t t = 1000000 + k * 200000;
      s.on_pose(pose_at(t, 100.0 + 0.5 * k, 50.0), t);
      s.on_scan(ring_scan(t, 1000, 90, 2.0f), t);
    }
    s.on_pose(pose_at(1000000 + 61 * 200000, 130.5, 50.0), 0);
    s.finish(0);
    return s.stats();
  };
  std::vector<GridGeometry> grown_maps, fixed_maps;
  const SlamStats grown = run(true, &grown_maps);
  const SlamStats fixed = run(false, &fixed_maps);
  EXPECT_EQ(grown.hits_outside_map, 0);
  EXPECT_GT(grown.map_growths, 0);
  ASSERT_FALSE(grown_maps.empty());
  // The first map starts around the first pose, the last holds the whole drive.
  const GridGeometry& first = grown_maps.front();
  EXPECT_LE(first.origin_x, 98.0f);
  EXPECT_GE(first.origin_x + first.width * first.meters_per_cell, 102.0f);
  const GridGeometry& last = grown_maps.back();
  EXPECT_LE(last.origin_x, 98.0f);
  EXPECT_GE(last.origin_x + last.width * last.meters_per_cell, 132.0f);
  EXPECT_LE(last.width * last.height, 800 * 200);  // whole 5 m blocks around the drive, not a box from (0, 0)
  // Explicit fixed map (botlab's 10 m around the origin): everything clipped, counted.
  EXPECT_GT(fixed.hits_outside_map, 1000);
  EXPECT_EQ(fixed.map_growths, 0);
  ASSERT_FALSE(fixed_maps.empty());
  EXPECT_EQ(fixed_maps.back().width, 200);
}

TEST(SlamSystemGrowth, SlamMapIsPublishedWithinItsSizeBudget) {
  // Mapping-only, 1 m ring scans near the origin: the map stays botlab's 10 m x 10 m (40000 cells); with a
  // budget of 10000 cells per scan it goes out every 4th scan.
  SlamParams p;
  p.mode = SlamMode::kMappingOnly;
  p.map_publish_cells_per_scan = 10000;  // the 10 m x 10 m start (40000 cells) every 4th scan
  int published = 0;
  SlamOutputs out;
  out.map = [&published](const OccupancyGrid&, int64_t, int64_t) { ++published; };
  SlamSystem s(p, out);
  const int scans = 40;
  for (int k = 0; k <= scans; ++k) {
    const int64_t t = 1000000 + k * 200000;
    s.on_pose(pose_at(t, 0.01 * k, 0.0), t);
    if (k < scans) s.on_scan(ring_scan(t, 1000, 90, 1.0f), t);
  }
  ASSERT_EQ(s.map().num_cells(), 40000u);
  EXPECT_EQ(s.stats().scans_processed, scans);
  EXPECT_EQ(published, scans / 4);
  EXPECT_EQ(s.stats().maps_deferred, scans - scans / 4);
  s.finish(0);
  EXPECT_EQ(published, scans / 4 + 1);  // the final map always goes out
}
