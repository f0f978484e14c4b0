// Planning time per query (A* + waypoint pruning) on every A* test case (botlab's in
// ../shared/botlab/astar when present, else the project's data/astar), and on a 1000 x 1000 cluttered
// map (seeded). Also the cost of taking a new map (distance transform + cost table + regions).
//   planning_benchmark [--benchmark_filter=REGEX] [--benchmark_repetitions=N]
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "planning/astar.hpp"
#include "planning/astar_cases.hpp"
#include "planning/path_pruning.hpp"
#include "planning/planning_test_grids.hpp"
#include "slam/map_file.hpp"

namespace {

using namespace botlab;

struct LoadedCase {
  std::string name;
  OccupancyGrid grid;
  std::vector<AStarQuery> queries;
};

std::vector<LoadedCase> load_cases() {
  std::string dir = std::string(BOTLAB_SHARED_DIR) + "/botlab/astar";
  if (!std::filesystem::is_directory(dir)) dir = std::string(BOTLAB_DATA_DIR) + "/astar";
  std::vector<LoadedCase> out;
  for (const AStarCaseFiles& c : find_cases(dir)) out.push_back({c.name, load_map(c.map_path), read_poses_file(c.poses_path).queries});
  return out;
}

void plan_and_prune(AStarPlanner& a, PlanResult* r, double sx, double sy, double gx, double gy) {
  a.plan(sx, sy, gx, gy, r);
  const std::vector<Pose2D> path =
      make_path(*r, a.distances(), {sx, sy, 0.0}, {gx, gy, 0.0}, std::nullopt, PruneParams{a.params().robot_radius_m});
  benchmark::DoNotOptimize(path.data());
}

// The 1000 x 1000 cluttered map: 5 cm cells (50 m x 50 m), 1500 random boxes of up to 0.6 m a side.
const OccupancyGrid& cluttered() {
  static const OccupancyGrid g = test::random_grid(1000, 1000, 0.0, 1500, 12, 12345);
  return g;
}

void BM_Cluttered1000(benchmark::State& state) {
  AStarPlanner a;
  a.set_map(cluttered());
  std::mt19937 rng(static_cast<uint32_t>(state.range(0)));
  std::uniform_int_distribution<int> u(0, 999);
  // Far-apart, traversable start and goal: the query of this seed.
  CellIndex s, t;
  do {
    s = {u(rng) / 10, u(rng)};
    t = {999 - u(rng) / 10, u(rng)};
  } while (!a.traversable(s.x, s.y) || !a.traversable(t.x, t.y));
  const GridGeometry& geo = cluttered().geometry();
  PlanResult r;
  for (auto _ : state) plan_and_prune(a, &r, geo.cell_center_x(s.x), geo.cell_center_y(s.y), geo.cell_center_x(t.x), geo.cell_center_y(t.y));
  state.counters["found"] = r.found();
  state.counters["expansions"] = static_cast<double>(r.expansions);
  state.counters["length_m"] = r.grid_length_m;
}
BENCHMARK(BM_Cluttered1000)->DenseRange(1, 5)->Unit(benchmark::kMillisecond);

void BM_NewMap1000(benchmark::State& state) {
  AStarPlanner a;
  OccupancyGrid g = cluttered();
  int flip = 0;
  for (auto _ : state) {
    g(500, 500) = (++flip % 2) ? test::kOccCell : test::kFreeCell;  // a changed obstacle: full recompute
    a.set_map(g);
  }
}
BENCHMARK(BM_NewMap1000)->Unit(benchmark::kMillisecond);

void BM_UnchangedMap1000(benchmark::State& state) {
  AStarPlanner a;
  a.set_map(cluttered());
  for (auto _ : state) a.set_map(cluttered());  // same obstacles: only the classification pass
}
BENCHMARK(BM_UnchangedMap1000)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  // One benchmark per test-case query (name: case/pair<N>), registered at run time.
  static const std::vector<LoadedCase> cases = load_cases();
  for (const LoadedCase& c : cases) {
    for (std::size_t i = 0; i < c.queries.size(); ++i) {
      const std::string name = "BM_Case/" + c.name + "/pair" + std::to_string(i + 1);
      benchmark::RegisterBenchmark(name.c_str(), [&c, i](benchmark::State& state) {
        AStarPlanner a;
        a.set_map(c.grid);
        const AStarQuery& q = c.queries[i];
        PlanResult r;
        for (auto _ : state) plan_and_prune(a, &r, q.start_x, q.start_y, q.goal_x, q.goal_y);
        state.counters["found"] = r.found();
        state.counters["expected"] = q.should_exist;
        state.counters["expansions"] = static_cast<double>(r.expansions);
      })->Unit(benchmark::kMicrosecond);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
