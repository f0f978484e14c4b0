// Simulator speed: one lidar revolution (300 beams cast on the grid) and the whole simulator
// stepping one simulated second (500 physics steps, 5 scans, odometry) in the obstacle arena.
#include <benchmark/benchmark.h>

#include "sim/mbot_sim.hpp"
#include "sim/world.hpp"

using namespace botlab;

namespace {
const World& arena() {
  static const World w = load_world(std::string(BOTLAB_DATA_DIR) + "/worlds/obstacle.world");
  return w;
}
}  // namespace

static void BM_LidarRevolution(benchmark::State& state) {
  LidarParams p;
  p.beams_per_rev = static_cast<int>(state.range(0));
  SpinningLidar lidar(p, 1, 1);
  std::vector<SimScan> out;
  int64_t t = 0;
  const int64_t period = 200000;
  for (auto _ : state) {
    out.clear();
    lidar.advance({t, {0.0, 0.5, 0.3}}, {t + period, {0.05, 0.5, 0.5}}, arena(), &out);
    t += period;
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * p.beams_per_rev);
}
BENCHMARK(BM_LidarRevolution)->Arg(300)->Arg(1000);

static void BM_SimulatedSecond(benchmark::State& state) {
  MbotSim sim(arena(), SimParams{});
  int i = 0;
  for (auto _ : state) {
    sim.set_command(0.0, (i++ % 2) ? 0.5 : -0.5);  // turn back and forth in place
    sim.step(1.0);
    benchmark::DoNotOptimize(sim.take_outputs());
  }
}
BENCHMARK(BM_SimulatedSecond)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
