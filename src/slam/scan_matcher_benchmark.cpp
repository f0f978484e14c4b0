// Speed of scan-to-map matching: a 180-beam scan (90 points after the stride) against a 10 m x 8 m
// room, with the local-map window of graph_slam (+-0.3 m, +-10 deg) and the two-stage loop window.
#include <cmath>

#include <benchmark/benchmark.h>

#include "slam/graph_slam.hpp"
#include "slam/scan_matcher.hpp"

namespace {

using botlab::Point2f;

std::vector<Point2f> room_walls() {
  std::vector<Point2f> pts;
  for (double t = -5.0; t <= 5.0; t += 0.01) {
    pts.push_back({static_cast<float>(t), -4.0f});
    pts.push_back({static_cast<float>(t), 4.0f});
    if (std::fabs(t) <= 4.0) {
      pts.push_back({-5.0f, static_cast<float>(t)});
      pts.push_back({5.0f, static_cast<float>(t)});
    }
    if (t > 1 && t < 2) pts.push_back({static_cast<float>(t), 1.0f});
  }
  return pts;
}

// End points seen from (0.3, -0.2, 0.2): the walls within 90 beams, expressed in the robot frame.
std::vector<Point2f> scan_from(const std::vector<Point2f>& walls, const botlab::Pose2D& p) {
  std::vector<Point2f> out;
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  for (std::size_t i = 0; i < walls.size(); i += walls.size() / 90) {
    const double dx = walls[i].x - p.x, dy = walls[i].y - p.y;
    out.push_back({static_cast<float>(c * dx + s * dy), static_cast<float>(-s * dx + c * dy)});
  }
  return out;
}

void BM_LocalMatch(benchmark::State& state) {
  const auto walls = room_walls();
  const auto grid = botlab::MatchGrid::from_points(walls);
  const botlab::Pose2D truth{0.3, -0.2, 0.2};
  const auto scan = scan_from(walls, truth);
  botlab::ScanMatcher m(botlab::GraphSlamParams{}.local_match);
  for (auto _ : state) benchmark::DoNotOptimize(m.match(scan, {0.45, -0.1, 0.25}, grid));
}
BENCHMARK(BM_LocalMatch)->Unit(benchmark::kMicrosecond);

void BM_LoopMatchTwoStage(benchmark::State& state) {
  const auto walls = room_walls();
  const auto grid = botlab::MatchGrid::from_points(walls);
  const auto scan = scan_from(walls, {0.3, -0.2, 0.2});
  const botlab::GraphSlamParams p;
  botlab::ScanMatcher coarse(p.loop.loop_match), fine(p.loop.loop_refine_match);
  for (auto _ : state) {
    const auto c = coarse.match(scan, {1.0, 0.4, 0.4}, grid);
    benchmark::DoNotOptimize(fine.match(scan, c.pose, grid));
  }
}
BENCHMARK(BM_LoopMatchTwoStage)->Unit(benchmark::kMicrosecond);

void BM_BuildLocalMap(benchmark::State& state) {
  const auto walls = room_walls();
  for (auto _ : state) benchmark::DoNotOptimize(botlab::MatchGrid::from_points(walls));
}
BENCHMARK(BM_BuildLocalMap)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
