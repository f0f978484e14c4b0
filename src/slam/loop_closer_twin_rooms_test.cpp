// The loop closer in a world built to fool a naive matcher (data/worlds/twin_rooms.world: two identical
// rooms off one corridor). The robot laps room A, drives the corridor to room B on a slippery floor
// (odometry reads a quarter of the distance, so the estimate in room B lies near room A), laps room B,
// comes back (slipping the same way, so the estimate returns near the truth) and laps room A again.
// Scans are cast in the simulator's world (sim/world.hpp) with seeded range noise.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/world.hpp"
#include "slam/loop_closer.hpp"

namespace botlab {
namespace {

const double kShift = 3.75;  // room B is room A moved this far along x

std::string world_path(const char* ext) { return std::string(BOTLAB_DATA_DIR) + "/worlds/twin_rooms." + ext; }

struct Route {
  std::vector<Pose2D> truth;
  std::vector<bool> slips;  // the step into this node was driven in the corridor on the slippery floor
};

// Nodes every 0.2 m along straight legs between waypoints; at a waypoint the robot turns in place in
// steps of at most 30 degrees, a node each.
Route make_route() {
  std::vector<std::pair<double, double>> lap = {{0.8, 1.3}, {-0.5, 1.4}, {-0.6, 3.4}, {1.2, 3.4}, {2.2, 2.6}, {1.0, 2.0}, {0.8, 1.3}};
  std::vector<std::pair<double, double>> wp = {{0.0, 0.0}, {0.8, 0.0}};
  for (const auto& p : lap) wp.push_back(p);
  wp.push_back({0.8, 0.0});
  wp.push_back({0.8 + kShift, 0.0});
  for (const auto& p : lap) wp.push_back({p.first + kShift, p.second});
  wp.push_back({0.8 + kShift, 0.0});
  wp.push_back({0.8, 0.0});
  for (const auto& p : lap) wp.push_back(p);
  Route r;
  Pose2D p{0, 0, 0};
  r.truth.push_back(p);
  r.slips.push_back(false);
  for (std::size_t k = 1; k < wp.size(); ++k) {
    const double dx = wp[k].first - p.x, dy = wp[k].second - p.y;
    const double len = std::hypot(dx, dy);
    const double heading = std::atan2(dy, dx);
    while (std::fabs(angle_diff(heading, p.theta)) > 1e-9) {
      const double d = angle_diff(heading, p.theta);
      p.theta = wrap_angle(p.theta + std::copysign(std::min(std::fabs(d), M_PI / 6), d));
      r.truth.push_back(p);
      r.slips.push_back(false);
    }
    const int steps = std::max(1, static_cast<int>(std::lround(len / 0.2)));
    const Pose2D start = p;
    const bool corridor = std::fabs(wp[k].second) < 1e-9 && std::fabs(wp[k - 1].second) < 1e-9 && len > 1.0;
    for (int i = 1; i <= steps; ++i) {
      p = {start.x + dx * i / steps, start.y + dy * i / steps, heading};
      r.truth.push_back(p);
      r.slips.push_back(corridor);
    }
  }
  return r;
}

// A scan at `pose`: 180 beams out to 6 m, range noise of 1 cm, as end points in the robot's frame.
std::vector<Point2f> scan(const World& world, const Pose2D& pose, std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Point2f> pts;
  for (int i = 0; i < 180; ++i) {
    const double a = i * M_PI / 90;
    const double r = world.cast_ray(pose.x, pose.y, std::cos(pose.theta + a), std::sin(pose.theta + a), 6.0);
    if (r < 0.15) continue;
    const double m = r + noise(*rng);
    pts.push_back({static_cast<float>(m * std::cos(a)), static_cast<float>(m * std::sin(a))});
  }
  return pts;
}

struct RunResult {
  std::vector<Pose2D> truth, chain, optimised;
  int wrong_edges = 0, right_edges = 0;
  int into_room_a_from_b = 0;  // wrong edges from nodes in room B
  LoopCloserStats stats;
};

// A loop edge is wrong when its measurement disagrees with the true relative pose by more than 0.5 m
// (the look-alike room is 3.75 m away), right within 0.15 m.
RunResult run(const LoopCloserParams& params, uint32_t seed) {
  const World world = load_world(world_path("world"));
  const Route route = make_route();
  std::mt19937 rng(seed);
  std::normal_distribution<double> step_noise(0.0, 1.0);
  LoopCloser lc(params);
  RunResult out;
  out.truth = route.truth;
  Pose2D chain = route.truth[0];
  for (std::size_t i = 0; i < route.truth.size(); ++i) {
    if (i > 0) {
      Pose2D z = relative(route.truth[i - 1], route.truth[i]);
      const double len = std::hypot(z.x, z.y);
      if (route.slips[i]) z.x *= 0.25, z.y *= 0.25;               // slipping wheels: a quarter of the distance
      z.theta += 0.005 * len + 0.003 * step_noise(rng);           // heading bias per metre and noise
      z.x += 0.005 * step_noise(rng);
      chain = compose(chain, z);
      const int n = static_cast<int>(i);
      lc.add_node(compose(lc.graph().nodes()[n - 1], z), scan(world, route.truth[i], &rng));
      lc.add_edge({n - 1, n, z, information_from_sigmas(0.02, 0.01), false});
    } else {
      lc.add_node(chain, scan(world, route.truth[0], &rng));
    }
    out.chain.push_back(chain);
    lc.process_newest();
  }
  lc.finish();
  out.optimised = lc.graph().nodes();
  out.stats = lc.stats();
  for (const auto& e : lc.graph().edges()) {
    if (!e.robust || !e.enabled) continue;
    const double err = distance(e.measurement, relative(route.truth[e.from], route.truth[e.to]));
    if (err > 0.5) ++out.wrong_edges;
    const Pose2D& t = route.truth[e.to];
    if (err > 0.5 && t.x > 2.75 && t.y > 0.75) ++out.into_room_a_from_b;
    if (err < 0.15) ++out.right_edges;
  }
  return out;
}

double mean_error(const std::vector<Pose2D>& est, const std::vector<Pose2D>& truth) {
  double s = 0;
  for (std::size_t i = 0; i < est.size(); ++i) s += distance(est[i], truth[i]);
  return s / static_cast<double>(est.size());
}

LoopCloserParams twin_params() {
  LoopCloserParams p;
  p.submap_nodes = 10;
  p.loop_min_slide_drop = 0.1;  // the corridor slides (full SLAM's setting): this test is about the rooms
  return p;
}

TEST(TwinRooms, WorldFileMatchesItsMap) {
  const World w = load_world(world_path("world"));
  EXPECT_FALSE(w.disc_collides(0, 0, 0.1));
  ASSERT_TRUE(std::ifstream(world_path("map")).good());
  EXPECT_TRUE(load_world(world_path("map")).ground_truth() == w.ground_truth());
  // Room B is room A moved by kShift: the look-alike is exact on the grid.
  const GridGeometry& g = w.geometry();
  const int shift = static_cast<int>(std::lround(kShift / g.meters_per_cell));
  int cells = 0, same = 0;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const double wx = g.origin_x + (x + 0.5) * g.meters_per_cell, wy = g.origin_y + (y + 0.5) * g.meters_per_cell;
      if (wx < -1.0 || wx > 2.6 || wy < 0.75 || wy > 3.9) continue;  // room A's inside
      ++cells;
      same += w.is_wall(x, y) == w.is_wall(x + shift, y);
    }
  EXPECT_GT(cells, 4000);
  EXPECT_EQ(same, cells);
}

// Without validation the matcher's score alone decides: the look-alike room is matched (the trap works).
TEST(TwinRooms, NaiveMatcherClosesIntoTheWrongRoom) {
  LoopCloserParams p = twin_params();
  p.loop_group_min_nodes = 1;
  p.loop_consistency_xy_m = 1e3, p.loop_consistency_rad = 1e3;  // every candidate agrees with everything
  p.loop_min_correction_m = 0, p.loop_min_correction_rad = 0;
  const RunResult r = run(p, 1);
  EXPECT_GT(r.into_room_a_from_b, 0) << "the world no longer fools a naive matcher";
}

// With validation (the defaults): no closure into the wrong room, true ones in room A's second lap,
// and the optimised poses are no further from the truth than the chain.
TEST(TwinRooms, WrongClosuresAreRejectedTrueOnesKept) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    const RunResult r = run(twin_params(), seed);
    std::printf("seed %u: candidates %d, chain-rejected %d, expired %d, ambiguous %d, confirmed %d, closures %d "
                "(wrong edges %d, right %d), switched off %d\n", seed, r.stats.loop_candidates, r.stats.loop_chain_rejected,
                r.stats.loop_candidates_expired, r.stats.loop_ambiguous, r.stats.loop_confirmed, r.stats.loop_closures,
                r.wrong_edges, r.right_edges, r.stats.loop_edges_switched_off);
    EXPECT_EQ(r.wrong_edges, 0) << "seed " << seed;
    EXPECT_GT(r.right_edges, 0) << "seed " << seed;
    EXPECT_GT(r.stats.loop_chain_rejected + r.stats.loop_candidates_expired, 0) << "seed " << seed;
    const double chain = mean_error(r.chain, r.truth), opt = mean_error(r.optimised, r.truth);
    EXPECT_LE(opt, chain) << "seed " << seed;
  }
}

}  // namespace
}  // namespace botlab
