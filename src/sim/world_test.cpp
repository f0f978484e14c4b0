#include "sim/world.hpp"

#include <cmath>
#include <fstream>
#include <queue>
#include <random>

#include <gtest/gtest.h>

#include "sim/world_file.hpp"

using namespace botlab;

namespace {

// 20 x 20 cells of 5 cm from (0, 0); a wall column at cell x = 15 (x in [0.75, 0.80)).
World column_world() {
  GridGeometry g{0.0, 0.0, 0.05, 20, 20};
  std::vector<uint8_t> w(g.num_cells(), 0);
  for (int y = 0; y < 20; ++y) w[g.index(15, y)] = 1;
  return World(g, w);
}

// Cells reachable from `start` through non-wall cells (4-connected).
int flood(const World& w, CellIndex start) {
  const GridGeometry& g = w.geometry();
  std::vector<uint8_t> seen(g.num_cells(), 0);
  std::queue<CellIndex> q;
  q.push(start);
  seen[g.index(start)] = 1;
  int n = 0;
  while (!q.empty()) {
    const CellIndex c = q.front();
    q.pop();
    ++n;
    for (const CellIndex d : {CellIndex{1, 0}, CellIndex{-1, 0}, CellIndex{0, 1}, CellIndex{0, -1}}) {
      const CellIndex m{c.x + d.x, c.y + d.y};
      if (!g.contains(m) || w.is_wall(m.x, m.y) || seen[g.index(m)]) continue;
      seen[g.index(m)] = 1;
      q.push(m);
    }
  }
  return n;
}

std::string error_of(const std::string& text) {
  try {
    parse_world_file(text, "test.world");
  } catch (const WorldFileError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(WorldRay, BeamTowardKnownWallGivesExactRange) {
  const World w = column_world();
  EXPECT_NEAR(w.cast_ray(0.325, 0.525, 1, 0, 12.0), 0.425, 1e-9);
  // At 30 degrees the ray crosses x = 0.75 after 0.425 / cos(30).
  const double a = M_PI / 6;
  EXPECT_NEAR(w.cast_ray(0.325, 0.3, std::cos(a), std::sin(a), 12.0), 0.425 / std::cos(a), 1e-9);
  // Away from the wall the ray leaves the grid: no return.
  EXPECT_LT(w.cast_ray(0.325, 0.525, -1, 0, 12.0), 0.0);
  // Beyond max range: no return.
  EXPECT_LT(w.cast_ray(0.325, 0.525, 1, 0, 0.4), 0.0);
  // From inside a wall: 0.
  EXPECT_EQ(w.cast_ray(0.77, 0.525, 1, 0, 12.0), 0.0);
  // Parallel to the wall, along a cell boundary column: never hits it.
  EXPECT_LT(w.cast_ray(0.70, 0.01, 0, 1, 12.0), 0.0);
}

TEST(WorldRay, HitPointIsOnAWallBoundaryAndPathIsFree) {
  // A random world; every hit must end on the boundary of a wall cell with only free cells before it.
  GridGeometry g{-1.0, -1.0, 0.05, 40, 40};
  std::mt19937 rng(3);
  std::vector<uint8_t> walls(g.num_cells(), 0);
  for (auto& c : walls) c = (rng() % 12 == 0);
  walls[g.index(20, 20)] = 0;
  const World w(g, walls);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI), off(0.001, 0.049);
  int hits = 0;
  for (int i = 0; i < 500; ++i) {
    const double x = g.cell_center_x(20) - 0.025 + off(rng), y = g.cell_center_y(20) - 0.025 + off(rng);
    const double a = ang(rng), dx = std::cos(a), dy = std::sin(a);
    const double r = w.cast_ray(x, y, dx, dy, 3.0);
    if (r < 0) continue;
    ++hits;
    for (double s = 0; s < r - 1e-6; s += 0.002) {
      const CellIndex c = g.world_to_cell(x + s * dx, y + s * dy);
      ASSERT_FALSE(w.is_wall(c.x, c.y)) << "wall before the hit at s=" << s << " of " << r;
    }
    const CellIndex c = g.world_to_cell(x + (r + 1e-6) * dx, y + (r + 1e-6) * dy);
    EXPECT_TRUE(w.is_wall(c.x, c.y));
  }
  EXPECT_GT(hits, 400);
}

TEST(WorldCollision, DiscAgainstWallCells) {
  const World w = column_world();
  EXPECT_FALSE(w.disc_collides(0.64, 0.5, 0.1));  // 0.11 m from the wall face at x = 0.75
  EXPECT_TRUE(w.disc_collides(0.66, 0.5, 0.1));
  EXPECT_TRUE(w.disc_collides(0.05, 0.5, 0.1));   // leaves the grid
}

TEST(WorldFile, WallOnCellCentresIsOneCellThick) {
  const World w = parse_world_file("grid 0 0 1 1\nwall 0.225 0.525 0.775 0.525  # one row\n", "t");
  EXPECT_EQ(w.geometry().width, 20);
  for (int x = 0; x < 20; ++x) {
    // Square ends extend by half the thickness: cells 4..15.
    EXPECT_EQ(w.is_wall(x, 10), x >= 4 && x <= 15) << x;
    EXPECT_FALSE(w.is_wall(x, 9));
    EXPECT_FALSE(w.is_wall(x, 11));
  }
}

TEST(WorldFile, LoopEnclosesAndDiagonalWallsDoNotLeak) {
  // A thin diagonal triangle: the inside must not connect to the outside.
  const World w = parse_world_file("grid -1 -1 2 2\nthickness 0.01\nloop -0.8 -0.7  0.8 -0.6  0.1 0.8\n", "t");
  const int inside = flood(w, w.geometry().world_to_cell(0.0, -0.2));
  const int outside = flood(w, {0, 0});
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
  // Every free cell is either inside or outside: the two regions do not touch.
  EXPECT_EQ(inside + outside + static_cast<int>(w.wall_count()), static_cast<int>(w.geometry().num_cells()));
}

TEST(WorldFile, BoxAndPolygonAreSolid) {
  const World w = parse_world_file("grid 0 0 2 2\nbox 0.5 0.5 0.4 0.2\npolygon 1.2 1.2 1.8 1.2 1.8 1.8 1.5 1.5 1.2 1.8\n", "t");
  const GridGeometry& g = w.geometry();
  EXPECT_TRUE(w.is_wall(g.world_to_cell(0.5, 0.5).x, g.world_to_cell(0.5, 0.5).y));
  EXPECT_TRUE(w.is_wall(g.world_to_cell(0.31, 0.41).x, g.world_to_cell(0.31, 0.41).y));
  EXPECT_FALSE(w.is_wall(g.world_to_cell(0.5, 0.65).x, g.world_to_cell(0.5, 0.65).y));
  // Box 0.4 x 0.2 covers 8 x 4 cells exactly (edges on cell boundaries).
  int box_cells = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) box_cells += w.is_wall(x, y);
  EXPECT_EQ(box_cells, 32);
  // The concave notch of the polygon is free, its body is wall.
  EXPECT_TRUE(w.is_wall(g.world_to_cell(1.5, 1.3).x, g.world_to_cell(1.5, 1.3).y));
  EXPECT_FALSE(w.is_wall(g.world_to_cell(1.5, 1.7).x, g.world_to_cell(1.5, 1.7).y));
}

TEST(WorldFile, GroundTruthIsWallsAndFree) {
  const World w = parse_world_file("wall -1 0 1 0\n", "t");
  const OccupancyGrid g = w.ground_truth();
  EXPECT_EQ(g.width(), 200);
  EXPECT_DOUBLE_EQ(g.geometry().origin_x, -5.0);
  std::size_t walls = 0;
  for (std::size_t i = 0; i < g.num_cells(); ++i) {
    EXPECT_TRUE(g.at_index(i) == 127 || g.at_index(i) == -127);
    walls += g.at_index(i) == 127;
  }
  EXPECT_EQ(walls, w.wall_count());
  EXPECT_EQ(World::from_grid(g).wall_count(), w.wall_count());
}

TEST(WorldFile, ErrorsNameFileAndLine) {
  EXPECT_EQ(error_of("wall 0 0 1 1\nfrobnicate 1 2\n"),
            "test.world:2: unknown statement 'frobnicate' (expected grid, thickness, wall, walls, loop, box or polygon)");
  EXPECT_EQ(error_of("# c\nwall 0 0 one 1\n"), "test.world:2: 'wall': 'one' is not a number");
  // A binary or huge token is quoted as an excerpt, never copied raw to the terminal.
  EXPECT_EQ(error_of("wall 0 0 1 \xff\n"), "test.world:1: 'wall': '\\xff' is not a number");
  EXPECT_EQ(error_of(std::string(100, 'w') + " 1\n"),
            "test.world:1: unknown statement '" + std::string(24, 'w') +
                "'... (expected grid, thickness, wall, walls, loop, box or polygon)");
  EXPECT_EQ(error_of("wall 0 0 1\n"), "test.world:1: 'wall' takes 4 to 5 numbers, got 3");
  EXPECT_EQ(error_of("walls 0 0 1\n"), "test.world:1: 'walls' takes x y pairs, got an odd count (3)");
  EXPECT_EQ(error_of("polygon 0 0 1 1\n"), "test.world:1: 'polygon' needs at least 3 points, got 2");
  EXPECT_EQ(error_of("wall 0 0 1 0\ngrid 0 0 1 1\n"), "test.world:2: 'grid' must come before any shape, and only once");
  EXPECT_EQ(error_of("\n\n\nwall 20 20 21 20\n"),
            "test.world:4: the shape covers no cell of the grid (outside it, or of zero size)");
  EXPECT_EQ(error_of("wall 0 0 0 0\n"), "test.world:1: a wall from a point to itself");
  EXPECT_EQ(error_of("thickness -1\n"), "test.world:1: thickness must be in (0, 5] m, got -1");
  EXPECT_EQ(error_of("grid 0 0 5000 5000 0.01\n"), "test.world:1: grid of 500000 x 500000 cells is too large (max 20000 a side)");
  EXPECT_EQ(error_of("# nothing\n"), "test.world: the world has no walls (no wall, walls, loop, box or polygon statement)");
  EXPECT_THROW(load_world("/nonexistent/x.world"), WorldFileError);
}

TEST(WorldFile, ShippedWorldsLoadWithAFreeStart) {
  for (const char* name : {"convex", "obstacle", "o_loop", "figure8", "e_shape", "maze", "ring_corridor", "twin_rooms"}) {
    const std::string path = std::string(BOTLAB_DATA_DIR) + "/worlds/" + name + ".world";
    if (!std::ifstream(path)) continue;  // worlds are added one by one
    const World w = load_world(path);
    EXPECT_FALSE(w.disc_collides(0, 0, 0.1)) << name;
    EXPECT_GT(w.wall_count(), 100u) << name;
    // The ground-truth .map next to it matches the world.
    const std::string map = std::string(BOTLAB_DATA_DIR) + "/worlds/" + name + ".map";
    if (std::ifstream(map)) {
      EXPECT_TRUE(load_world(map).ground_truth() == w.ground_truth()) << name;
    }
  }
}
