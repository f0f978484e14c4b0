#include "slam/loop_closer.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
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
  // The drift of these tests' chains is larger than a filter's or a scan matcher's.
  p.loop_consistency_xy_per_m = 0.05;
  p.loop_consistency_rad_per_m = 0.04;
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

// Candidate validation on hand-built graphs (no scans): a chain of nodes 0.2 m apart around a 4 m x 2 m
// rectangle driven twice, the chain's estimates bent by a heading bias; candidates join a node of the
// second lap to the same place on the first.
struct Chain {
  std::vector<Pose2D> truth;
  LoopCloser lc;
  explicit Chain(const LoopCloserParams& p, double bias_rad_per_step = 0.002) : lc(p) {
    Pose2D t{0, 0, 0};
    for (int lap = 0; lap < 2; ++lap)
      for (double side : {4.0, 2.0, 4.0, 2.0}) {
        for (int i = 0; i < static_cast<int>(std::lround(side / 0.2)); ++i) {
          truth.push_back(t);
          t = compose(t, {0.2, 0, 0});
        }
        t = compose(t, {0, 0, M_PI / 2});
      }
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (i == 0) {
        lc.add_node(truth[0], {});
        continue;
      }
      Pose2D z = relative(truth[i - 1], truth[i]);
      z.theta += bias_rad_per_step;
      const int n = static_cast<int>(i);
      lc.add_node(compose(lc.graph().nodes()[n - 1], z), {});
      lc.add_edge({n - 1, n, z, information_from_sigmas(0.02, 0.01), false});
    }
  }
  int lap() const { return static_cast<int>(truth.size()) / 2; }
  // The true closure from node `to - lap()` to node `to`, moved by `offset` (in the `from` frame).
  PoseGraphEdge closure(int to, const Pose2D& offset = {}) const {
    const int from = to - lap();
    return {from, to, compose(relative(truth[from], truth[to]), offset), information_from_sigmas(0.05, 0.02), true};
  }
  int loop_edges() const {
    int n = 0;
    for (const auto& e : lc.graph().edges()) n += e.robust && e.enabled;
    return n;
  }
  bool has_edge_to(int to, const Pose2D& measurement) const {
    for (const auto& e : lc.graph().edges())
      if (e.robust && e.enabled && e.to == to && distance(e.measurement, measurement) < 1e-9) return true;
    return false;
  }
};

LoopCloserParams validation_params() {
  LoopCloserParams p;
  p.loop_group_min_nodes = 3;
  p.loop_group_window_nodes = 1000;  // the hand-built chain is complete before the candidates come
  return p;
}

TEST(LoopCloserValidation, ConsistentGroupIsAcceptedOnlyWhenComplete) {
  Chain c(validation_params());
  const int n = static_cast<int>(c.truth.size());
  c.lc.add_candidate(c.closure(n - 10));
  c.lc.add_candidate(c.closure(n - 7));
  EXPECT_EQ(c.loop_edges(), 0) << "two candidates are not a group yet";
  c.lc.add_candidate(c.closure(n - 4));
  EXPECT_EQ(c.loop_edges(), 3);
  // A fourth that agrees with the accepted ones goes in at once.
  c.lc.add_candidate(c.closure(n - 1));
  EXPECT_EQ(c.loop_edges(), 4);
  const double before = distance(c.lc.graph().nodes().back(), c.truth.back());
  c.lc.finish();
  EXPECT_LT(distance(c.lc.graph().nodes().back(), c.truth.back()), 0.6 * before);
}

TEST(LoopCloserValidation, OutlierAmongAGroupIsRejected) {
  Chain c(validation_params());
  const int n = static_cast<int>(c.truth.size());
  const PoseGraphEdge wrong = c.closure(n - 5, {0.6, 0.0, 0.0});  // a look-alike place 0.6 m off
  for (int to : {n - 12, n - 9}) c.lc.add_candidate(c.closure(to));
  c.lc.add_candidate(wrong);
  for (int to : {n - 3, n - 1}) c.lc.add_candidate(c.closure(to));
  EXPECT_EQ(c.loop_edges(), 4);
  EXPECT_FALSE(c.has_edge_to(wrong.to, wrong.measurement));
}

TEST(LoopCloserValidation, CorrectionBeyondTheChainsDriftIsRejected) {
  // No drift at all: the chain is exact, so a candidate that moves a node by 1 m is a look-alike.
  Chain c(validation_params(), 0.0);
  const int n = static_cast<int>(c.truth.size());
  for (int to : {n - 9, n - 6, n - 3}) c.lc.add_candidate(c.closure(to, {1.0, 0.0, 0.0}));
  EXPECT_EQ(c.loop_edges(), 0);
  EXPECT_EQ(c.lc.stats().loop_chain_rejected, 3);
}

TEST(LoopCloserValidation, TwoRivalGroupsAreBothHeld) {
  // Two look-alike places, each with its own consistent group: neither is trusted.
  Chain c(validation_params(), 0.0005);
  const int n = static_cast<int>(c.truth.size());
  for (int k = 0; k < 3; ++k) {
    c.lc.add_candidate(c.closure(n - 28 + 2 * k));  // along one straight side
    c.lc.add_candidate(c.closure(n - 27 + 2 * k, {0.0, 0.35, 0.0}));
  }
  EXPECT_EQ(c.lc.stats().loop_chain_rejected, 0);
  EXPECT_EQ(c.loop_edges(), 0);
  EXPECT_GT(c.lc.stats().loop_ambiguous, 0);
}

TEST(LoopCloserValidation, SeededRandomCasesNeverAcceptAnOutlier) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 1.0);
    Chain c(validation_params(), 0.0005 + 0.0015 * u(rng));
    const int n = static_cast<int>(c.truth.size());
    std::vector<PoseGraphEdge> wrong;
    int accepted_right = 0;
    for (int to = n - 20; to < n; to += 2) {
      if (u(rng) < 0.3) {  // an outlier: 0.5-1 m off in a random direction, or 0.15-0.3 rad turned
        const double a = 2 * M_PI * u(rng), r = 0.6 + 0.4 * u(rng);
        const Pose2D off = u(rng) < 0.5 ? Pose2D{r * std::cos(a), r * std::sin(a), 0.0}
                                        : Pose2D{0.0, 0.0, (u(rng) < 0.5 ? -1 : 1) * (0.2 + 0.15 * u(rng))};
        wrong.push_back(c.closure(to, off));
        c.lc.add_candidate(wrong.back());
      } else {  // a true closure with the matcher's noise
        c.lc.add_candidate(c.closure(to, {0.02 * g(rng), 0.02 * g(rng), 0.01 * g(rng)}));
        ++accepted_right;
      }
    }
    for (const auto& w : wrong)
      EXPECT_FALSE(c.has_edge_to(w.to, w.measurement)) << "seed " << seed << " outlier to " << w.to << " of " << n;
    if (accepted_right >= 5) {
      EXPECT_GT(c.loop_edges(), 0) << "seed " << seed;
    }
  }
}

TEST(LoopCloserValidation, ResidualGateSwitchesOffAWrongEdge) {
  LoopCloserParams p = validation_params();
  p.loop_group_min_nodes = 1;  // no group test: every candidate is an edge at once
  p.loop_consistency_xy_m = 1e3, p.loop_consistency_rad = 1e3;
  p.loop_max_residual_sigmas = 5.0;
  Chain c(p), reference(p);
  const int n = static_cast<int>(c.truth.size());
  for (int to = n - 20; to < n; to += 2) c.lc.add_candidate(c.closure(to)), reference.lc.add_candidate(c.closure(to));
  const PoseGraphEdge wrong = c.closure(n - 11, {1.0, 0.0, 0.3});
  c.lc.add_candidate(wrong);
  c.lc.finish();
  reference.lc.finish();
  EXPECT_EQ(c.lc.stats().loop_edges_switched_off, 1);
  EXPECT_EQ(reference.lc.stats().loop_edges_switched_off, 0);
  EXPECT_FALSE(c.has_edge_to(wrong.to, wrong.measurement));
  // Switched off and optimised again from the poses before: as if the wrong edge had never been.
  EXPECT_LT(distance(c.lc.graph().nodes().back(), reference.lc.graph().nodes().back()), 1e-6);
}

TEST(LoopCloserValidation, BadParametersAndCandidatesAreNamed) {
  LoopCloserParams p;
  p.loop_group_min_nodes = 0;
  try {
    LoopCloser lc(p);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("loop_group_min_nodes"), std::string::npos) << e.what();
  }
  p = {};
  p.loop_consistency_xy_m = -1;
  EXPECT_THROW(validate(p), std::invalid_argument);
  LoopCloser lc;
  lc.add_node({}, {});
  lc.add_node({0.2, 0, 0}, {});
  EXPECT_THROW(lc.add_candidate({1, 0, {}, Eigen::Matrix3d::Identity(), true}), std::invalid_argument);
  EXPECT_THROW(lc.add_candidate({0, 5, {}, Eigen::Matrix3d::Identity(), true}), std::invalid_argument);
}

}  // namespace
}  // namespace botlab
