#include "slam/loop_closer.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace botlab {
namespace {

// Wall points of a 6 m x 4 m room with two boxes of different sizes (so that no place looks like
// another turned or shifted), every 2.5 cm.
std::vector<Point2f> room(double dx = 0.0) {
  std::vector<Point2f> pts;
  const auto segment = [&](double x0, double y0, double x1, double y1) {
    const int n = static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 0.025);
    for (int i = 0; i <= n; ++i) {
      const double a = static_cast<double>(i) / n;
      pts.push_back({static_cast<float>(dx + x0 + a * (x1 - x0)), static_cast<float>(y0 + a * (y1 - y0))});
    }
  };
  const auto box = [&](double x0, double y0, double x1, double y1) {
    segment(x0, y0, x1, y0), segment(x1, y0, x1, y1), segment(x1, y1, x0, y1), segment(x0, y1, x0, y0);
  };
  box(-1.5, -1.0, 4.5, 3.0);
  box(0.8, 0.7, 1.3, 1.0);
  box(2.0, 1.4, 2.3, 2.2);
  return pts;
}

// The points within 4 m of `pose`, in its frame (no occlusion: enough for matching).
std::vector<Point2f> view(const std::vector<Point2f>& world, const Pose2D& pose) {
  std::vector<Point2f> out;
  const Pose2D inv = inverse(pose);
  for (const auto& p : world) {
    if (std::hypot(p.x - pose.x, p.y - pose.y) > 4.0) continue;
    const Pose2D q = compose(inv, Pose2D{p.x, p.y, 0.0});
    out.push_back({static_cast<float>(q.x), static_cast<float>(q.y)});
  }
  return out;
}

// A rectangle loop (3 m x 2 m, nodes 0.2 m apart, turns in place of 90 degrees in 3 nodes), driven
// once and then along its first side again.
std::vector<Pose2D> loop_path() {
  std::vector<Pose2D> path;
  Pose2D p{0, 0, 0};
  const double sides[] = {3.0, 2.0, 3.0, 2.0, 1.6};
  for (int s = 0; s < 5; ++s) {
    for (int i = 0; i < static_cast<int>(std::lround(sides[s] / 0.2)); ++i) {
      path.push_back(p);
      p = compose(p, {0.2, 0, 0});
    }
    for (int k = 0; k < 3 && s < 4; ++k) {
      path.push_back(p);
      p = compose(p, {0, 0, M_PI / 6});
    }
  }
  return path;
}

LoopCloserParams test_params() {
  LoopCloserParams p;
  p.submap_nodes = 10;
  p.loop_every_nodes = 1;
  p.loop_search_radius_m = 2.0;
  p.optimize_every_closures = 2;
  return p;
}

// Consecutive edges with a heading bias: the chain drifts, the loop closures pull it back.
TEST(LoopCloser, SquareLoopWithDriftIsPulledBack) {
  const auto world = room();
  const auto truth = loop_path();
  LoopCloser lc(test_params());
  const double bias = 0.006;  // rad per step: ~0.3 rad over the loop
  Pose2D est, chain;  // chain: the edges alone (dead reckoning)
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (i > 0) {
      Pose2D z = relative(truth[i - 1], truth[i]);
      z.theta += bias;
      est = compose(lc.graph().nodes().back(), z);
      chain = compose(chain, z);
    }
    lc.add_node(est, view(world, truth[i]));
    if (i > 0)
      lc.add_edge({static_cast<int>(i) - 1, static_cast<int>(i), relative(lc.graph().nodes()[i - 1], est),
                   information_from_sigmas(0.02, 0.01), false});
    lc.process_newest();
  }
  const double drift = distance(chain, truth.back());
  ASSERT_GT(drift, 0.3) << "the test's drift is too small to show anything";
  lc.finish();
  EXPECT_GT(lc.stats().loop_closures, 0);
  EXPECT_GT(lc.stats().optimizations, 0);
  const Pose2D& end = lc.graph().nodes().back();
  EXPECT_LT(distance(end, truth.back()), 0.05) << "drift before: " << drift;
  // The heading: every edge is biased, so the last few since a closure keep some of it.
  const double heading_drift = std::fabs(angle_diff(chain.theta, truth.back().theta));
  EXPECT_LT(std::fabs(angle_diff(end.theta, truth.back().theta)), 0.2 * heading_drift);
}

// The estimate puts the robot back where it started while it is in another room of a different size
// with its pillar elsewhere (some walls can be lined up, not the whole scan): no closure is accepted.
TEST(LoopCloser, WrongCandidateIsRejected) {
  const auto world = room();
  LoopCloser lc(test_params());
  const auto truth = loop_path();
  for (std::size_t i = 0; i < 30; ++i) {
    lc.add_node(truth[i], view(world, truth[i]));
    if (i > 0)
      lc.add_edge({static_cast<int>(i) - 1, static_cast<int>(i), relative(truth[i - 1], truth[i]),
                   information_from_sigmas(0.02, 0.01), false});
    lc.process_newest();
  }
  // The other room: a 4.4 m x 2.6 m hall with one square pillar, seen from near the first nodes' place.
  std::vector<Point2f> other;
  for (int i = 0; i <= 176; ++i) {
    const float a = static_cast<float>(i) * 0.025f;
    other.push_back({-1.0f + a, -1.2f}), other.push_back({-1.0f + a, 1.4f});
    if (i <= 104) other.push_back({-1.0f, -1.2f + a}), other.push_back({3.4f, -1.2f + a});
  }
  for (int i = 0; i <= 20; ++i) {
    const float a = static_cast<float>(i) * 0.025f;
    other.push_back({1.5f + a, 0.3f}), other.push_back({1.5f + a, 0.8f});
    other.push_back({1.5f, 0.3f + a}), other.push_back({2.0f, 0.3f + a});
  }
  const int before = lc.stats().loop_closures;
  for (int k = 0; k < 6; ++k) {
    const Pose2D p{0.2 * k, 0.05, 0.0};
    const int n = static_cast<int>(lc.graph().size());
    lc.add_node(p, view(other, p));
    lc.add_edge({n - 1, n, relative(lc.graph().nodes()[n - 1], p), information_from_sigmas(0.02, 0.01), false});
    lc.process_newest();
  }
  EXPECT_GT(lc.stats().loop_attempts, 0);
  EXPECT_EQ(lc.stats().loop_closures, before);
}

TEST(LoopCloser, RecentPointsAreInTheMapFrame) {
  LoopCloser lc;
  lc.add_node({1, 0, 0}, {{1.0f, 0.0f}});
  lc.add_node({0, 2, M_PI / 2}, {{1.0f, 0.0f}});
  std::vector<Point2f> pts;
  lc.recent_points(1, &pts);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_NEAR(pts[0].x, 0.0, 1e-6);
  EXPECT_NEAR(pts[0].y, 3.0, 1e-6);
  lc.recent_points(5, &pts);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_NEAR(pts[0].x, 2.0, 1e-6);
  // No closure without finished submaps; finish() still optimises once (a chain without edges).
  EXPECT_FALSE(lc.process_newest());
  EXPECT_TRUE(lc.finish());
  EXPECT_FALSE(lc.finish());
}

}  // namespace
}  // namespace botlab
