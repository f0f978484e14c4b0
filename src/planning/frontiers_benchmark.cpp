// Frontier search and exploration update times on a maze-like 20 m x 20 m map at 5 cm (400 x 400 cells),
// half explored.
#include <benchmark/benchmark.h>

#include <random>

#include "planning/exploration.hpp"
#include "planning/exploration_test_util.hpp"
#include "planning/frontiers.hpp"

namespace botlab {
namespace {

OccupancyGrid half_explored_maze(int n = 400) {
  GridGeometry g;
  g.origin_x = -10;
  g.origin_y = -10;
  g.width = g.height = n;
  OccupancyGrid m(g);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> door(2, 36);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n / 2 + 20; ++x) m(x, y) = test::kFreeLogOdds;
  // Walls every 2 m with a 0.6 m door at a random place in each 2 m stretch.
  for (int k = 40; k < n; k += 40)
    for (int s = 0; s < n; s += 40) {
      const int d = door(rng);
      for (int i = 0; i < 40; ++i) {
        if (i >= d && i < d + 12) continue;  // a 0.6 m door
        if (s + i < n) {
          if (m(k, s + i) != 0) m(k, s + i) = test::kWallLogOdds;
          if (m(s + i, k) != 0) m(s + i, k) = test::kWallLogOdds;
        }
      }
    }
  return m;
}

void BM_FindFrontiers(benchmark::State& state) {
  const OccupancyGrid map = half_explored_maze();
  DistanceFieldParams dp;
  dp.unknown_is_obstacle = true;
  const DistanceField dist(map, dp);
  for (auto _ : state) {
    FrontierSet fs = find_frontiers(map, dist, Pose2D{-9, -9, 0}, FrontierParams{});
    benchmark::DoNotOptimize(fs.frontiers.data());
  }
  state.counters["cells"] = static_cast<double>(map.num_cells());
}
BENCHMARK(BM_FindFrontiers)->Unit(benchmark::kMillisecond);

void BM_ExplorationUpdateOnNewMap(benchmark::State& state) {
  const OccupancyGrid map = half_explored_maze();
  // A planner that answers at once: the benchmark measures the state machine and the frontier search.
  Exploration ex(ExplorationParams{}, [](const Pose2D& s, const Pose2D& g, const OccupancyGrid&) {
    return PathQueryResult{true, {s, g}, ""};
  });
  const Pose2D pose{-9, -9, 0};
  int64_t t = 0;
  for (auto _ : state) {
    ExplorationStep s = ex.update(t += 200000, &pose, &map);
    benchmark::DoNotOptimize(s.status.state);
  }
}
BENCHMARK(BM_ExplorationUpdateOnNewMap)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace botlab

BENCHMARK_MAIN();
