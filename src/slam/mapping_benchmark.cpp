// Mapping speed: time per 300-beam scan (target <= 0.5 ms median on one core), and the offline
// real-time factor of slam_main --mapping-only on a shipped log.
//   build/bin/mapping_benchmark --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "slam/mapping.hpp"
#include "slam/slam_offline.hpp"

using namespace botlab;

namespace {
// A 300-beam scan taken while driving at 0.3 m/s and turning at 1 rad/s inside a 4 m x 4 m room,
// ranges to the walls with 1 cm noise and 2% dropouts.
struct ScanCase {
  LaserScan scan;
  Pose2D start, end;
};
ScanCase make_case(uint32_t seed, double x, double y, double th) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ScanCase c;
  c.start = {x, y, th};
  c.end = {x + 0.06 * std::cos(th), y + 0.06 * std::sin(th), wrap_angle(th + 0.2)};
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    const Pose2D p = interpolate(c.start, c.end, static_cast<double>(i) / (n - 1));
    const double dir = p.theta - a, dx = std::cos(dir), dy = std::sin(dir);
    // Distance to the walls of the room [-2, 2] x [-2, 2].
    const double tx = dx > 0 ? (2 - p.x) / dx : (dx < 0 ? (-2 - p.x) / dx : 1e9);
    const double ty = dy > 0 ? (2 - p.y) / dy : (dy < 0 ? (-2 - p.y) / dy : 1e9);
    const double r = std::min(tx, ty) + noise(rng);
    c.scan.ranges.push_back(u(rng) < 0.02 ? 0.0f : static_cast<float>(r));
    c.scan.thetas.push_back(static_cast<float>(a));
    c.scan.times.push_back(1000000 + 200000LL * i / (n - 1));
  }
  c.scan.utime = c.scan.times.back();
  return c;
}
}  // namespace

static void BM_MapScan300Beams(benchmark::State& state) {
  std::vector<ScanCase> cases;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(-1.5, 1.5), ang(-kPi, kPi);
  for (int k = 0; k < 64; ++k) cases.push_back(make_case(k, pos(rng), pos(rng), ang(rng)));
  OccupancyGrid grid = OccupancyGrid::centered(10.0, 10.0, 0.05);
  Mapper mapper;
  std::size_t k = 0;
  for (auto _ : state) {
    const ScanCase& c = cases[k++ % cases.size()];
    benchmark::DoNotOptimize(mapper.update(c.scan, c.start, c.end, &grid));
  }
  state.SetItemsProcessed(state.iterations() * 300);
}
BENCHMARK(BM_MapScan300Beams)->Unit(benchmark::kMicrosecond);

// Offline slam_main --mapping-only on a log (no output files): the real-time factor as a counter.
static void BM_OfflineMappingRealTimeFactor(benchmark::State& state) {
  std::string log = BOTLAB_DATA_DIR "/obstacle_10mx10m_5cm.log";
  if (!std::filesystem::exists(log)) log = BOTLAB_SHARED_DIR "/botlab/logs/sweep_drive_square_10mx10m_5cm.log";
  if (!std::filesystem::exists(log)) {
    state.SkipWithError("no log to map");
    return;
  }
  SlamRunOptions opt;
  opt.pose_channel = "TRUE_POSE";
  opt.quiet = true;
  double rtf = 0, ms_per_scan = 0, scans = 0;
  for (auto _ : state) {
    const OfflineResult r = run_slam_offline(log, opt, SlamParams{});
    rtf = r.summary["real_time_factor"].get<double>();
    ms_per_scan = r.summary["ms_per_scan"].get<double>();
    scans = static_cast<double>(r.stats.scans_processed);
  }
  state.counters["real_time_factor"] = rtf;
  state.counters["ms_per_scan"] = ms_per_scan;
  state.counters["scans"] = scans;
  state.SetLabel(std::filesystem::path(log).filename().string());
}
BENCHMARK(BM_OfflineMappingRealTimeFactor)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
