// Frame cost of the viewer's drawing code: a 10 m map at 5 cm, a 300-beam scan, 1000 particles, three
// traces of 5000 points and a path, drawn into a 1000 px wide canvas (the live window redraws at 20 Hz).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "botgui/draw.hpp"
#include "botgui/state_model.hpp"
#include "slam/occupancy_grid_msg.hpp"

using namespace botlab;
using namespace botlab::gui;

namespace {

StateModel busy_state() {
  StateModel m;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> noise(-30, 30);
  OccupancyGrid g = OccupancyGrid::centered(10.0, 10.0, 0.05);
  for (int y = 40; y < 160; ++y) {
    for (int x = 40; x < 160; ++x) {
      const bool wall = x == 40 || x == 159 || y == 40 || y == 159;
      g(x, y) = wall ? 120 : static_cast<int8_t>(-80 + noise(rng));
    }
  }
  m.on_map(grid_to_msg(g, 1));
  for (int i = 0; i < 5000; ++i) {
    const double a = 2 * M_PI * i / 5000.0;
    const int64_t t = 1000 + 10000 * i;
    for (int s = 0; s < kNumPoseSources; ++s) {
      m.on_pose(static_cast<PoseSource>(s), TimedPose{t, {(2.0 + 0.1 * s) * std::cos(a), 2.0 * std::sin(a), a}});
    }
  }
  lidar_t scan;
  scan.utime = 1000 + 10000 * 4990;
  scan.num_ranges = 300;
  for (int k = 0; k < 300; ++k) {
    scan.ranges.push_back(2.5f);
    scan.thetas.push_back(static_cast<float>(2 * M_PI * k / 300));
    scan.times.push_back(scan.utime + 600 * k);
    scan.intensities.push_back(0);
  }
  m.on_scan(scan);
  particles_t ps;
  ps.num_particles = 1000;
  std::normal_distribution<double> n(0.0, 0.05);
  for (int i = 0; i < 1000; ++i) {
    particle_t p{};
    p.pose.x = static_cast<float>(2.0 + n(rng));
    p.pose.y = static_cast<float>(n(rng));
    p.weight = 1e-3;
    ps.particles.push_back(p);
  }
  m.on_particles(ps);
  return m;
}

void BM_DrawFrame(benchmark::State& st) {
  const StateModel m = busy_state();
  Renderer r;
  const cv::Size size = canvas_size_for_width(1000, r.style());
  const ViewTransform v = fitted_view(m.state(), size, r.style(), true, false);
  Layers layers;
  layers.distances = st.range(0) != 0;
  cv::Mat canvas(size, CV_8UC3);
  for (auto _ : st) {
    r.draw(m.state(), v, layers, Cursor{true, 300, 300}, &canvas);
    benchmark::DoNotOptimize(canvas.data);
  }
}
BENCHMARK(BM_DrawFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// A new map every frame (the worst case: the composed map image and the distance overlay are rebuilt).
void BM_DrawFrameNewMap(benchmark::State& st) {
  StateModel m = busy_state();
  const occupancy_grid_t msg = grid_to_msg(*m.state().map, 2);
  Renderer r;
  const cv::Size size = canvas_size_for_width(1000, r.style());
  const ViewTransform v = fitted_view(m.state(), size, r.style(), true, false);
  Layers layers;
  layers.distances = st.range(0) != 0;
  cv::Mat canvas(size, CV_8UC3);
  for (auto _ : st) {
    m.on_map(msg);  // includes the frontier computation of the state model
    r.draw(m.state(), v, layers, Cursor{}, &canvas);
    benchmark::DoNotOptimize(canvas.data);
  }
}
BENCHMARK(BM_DrawFrameNewMap)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
