// Time per scan of Monte Carlo localization (predict + weight + resample) against the particle count,
// on a 10 m x 10 m map at 5 cm with a 300-beam scan of a moving robot (the test room of
// mcl_test_world.hpp). A 10 Hz lidar leaves 100 ms per scan on one core.
//   build/bin/localization_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>

#include "slam/mcl_test_world.hpp"
#include "slam/particle_filter.hpp"

using namespace botlab;
using namespace botlab::mcltest;

namespace {
struct Scans {
  std::vector<LaserScan> scans;
  std::vector<Pose2D> odom;  // odometry at each scan boundary
};
const Scans& scans() {
  static const Scans s = [] {
    Scans r;
    const auto boxes = room();
    std::mt19937 rng(1);
    Odometry odo(2);
    for (int k = 0; k < 50; ++k) {
      r.odom.push_back(odo.at(truth_at, 0.2 * k));
      r.scans.push_back(simulate_scan(boxes, truth_at, 0.2 * k, {}, rng));
    }
    r.odom.push_back(odo.at(truth_at, 0.2 * 50));
    return r;
  }();
  return s;
}

void BM_LocalizationScan(benchmark::State& state) {
  ParticleFilterParams p;
  p.num_particles = static_cast<int>(state.range(0));
  p.resample_ess_fraction = 1.01;  // resample every scan: the worst case
  ParticleFilter pf(p);
  pf.set_map(room_map(room()));
  pf.initialize_at(truth_at(0.0));
  const Scans& s = scans();
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k % s.scans.size();
    if (i == 0 && k > 0) {  // restart the loop of scans
      state.PauseTiming();
      pf.initialize_at(truth_at(0.0));
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(pf.update(s.scans[i], s.odom[i], s.odom[i + 1]));
    ++k;
  }
  state.counters["beams"] = pf.quality().num_beams;
}

void BM_SensorModelMapUpdate(benchmark::State& state) {
  // SLAM: the likelihood table after a scan changed a few obstacle cells (window) or the whole map.
  OccupancyGrid g = room_map(room());
  SensorModel m;
  m.set_map(g);
  int toggle = 0;
  for (auto _ : state) {
    if (state.range(0) == 0) {
      for (int x = 100; x < 110; ++x) g(x, 60) = (toggle & 1) ? 50 : -50;
      ++toggle;
      benchmark::DoNotOptimize(m.update_map(g));
    } else {
      m.set_map(g);
    }
  }
}
}  // namespace

BENCHMARK(BM_LocalizationScan)->Arg(100)->Arg(300)->Arg(1000)->Arg(3000)->Arg(10000)->Arg(30000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SensorModelMapUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
