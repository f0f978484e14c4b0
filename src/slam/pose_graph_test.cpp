#include "slam/pose_graph.hpp"

#include <cmath>
#include <random>

#include <stdexcept>

#include <gtest/gtest.h>

namespace botlab {
namespace {

// A square loop of 4 x 10 steps: odometry edges with a heading bias, plus one loop closure back to 0.
struct Loop {
  std::vector<Pose2D> truth;
  PoseGraph graph;
};

Loop make_loop(bool with_closure, bool with_wrong_closure) {
  Loop l;
  Pose2D p;
  for (int i = 0; i < 40; ++i) {
    l.truth.push_back(p);
    p = compose(p, {0.5, 0, (i % 10 == 9) ? kPi / 2 : 0.0});
  }
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 0.01);
  Pose2D est;
  l.graph.add_node(est);
  for (int i = 1; i < 40; ++i) {
    Pose2D z = relative(l.truth[i - 1], l.truth[i]);
    z = {z.x + n(rng), z.y + n(rng), z.theta + 0.02};  // biased heading: drift
    est = compose(est, z);
    l.graph.add_node(est);
    l.graph.add_edge({i - 1, i, z, information_from_sigmas(0.02, 0.02), false});
  }
  if (with_closure)
    l.graph.add_edge({0, 39, relative(l.truth[0], l.truth[39]), information_from_sigmas(0.01, 0.005), true});
  if (with_wrong_closure)
    l.graph.add_edge({5, 25, {3.0, 2.0, 1.0}, information_from_sigmas(0.01, 0.005), true});
  return l;
}

double max_error(const Loop& l) {
  double m = 0;
  for (std::size_t i = 0; i < l.truth.size(); ++i) m = std::max(m, distance(l.truth[i], l.graph.nodes()[i]));
  return m;
}

TEST(PoseGraph, ConsistentGraphIsAFixedPoint) {
  PoseGraph g;
  g.add_node({0, 0, 0});
  g.add_node({1, 0, 0.5});
  g.add_edge({0, 1, {1, 0, 0.5}, Eigen::Matrix3d::Identity(), false});
  const auto r = g.optimize();
  EXPECT_NEAR(r.final_chi2, 0.0, 1e-12);
  EXPECT_NEAR(g.nodes()[1].x, 1.0, 1e-9);
}

TEST(PoseGraph, LoopClosureRemovesDrift) {
  Loop open = make_loop(false, false), closed = make_loop(true, false);
  const double before = max_error(closed);
  closed.graph.optimize();
  EXPECT_GT(before, 0.5);
  EXPECT_LT(max_error(closed), 0.25 * before);
  EXPECT_LT(closed.graph.chi2(), 1e-3 * 1e6);
  open.graph.optimize();  // no closure: nothing to correct
  EXPECT_NEAR(max_error(open), before, 1e-6);
}

TEST(PoseGraph, RobustKernelLimitsAWrongClosure) {
  Loop good = make_loop(true, false), bad = make_loop(true, true);
  good.graph.optimize();
  PoseGraphParams p;
  p.max_iterations = 30;
  bad.graph.optimize(p);
  // The wrong closure (5 -> 25 far from the truth) moves the result, but the map stays near the good one.
  EXPECT_LT(max_error(bad), max_error(good) + 0.5);
}

TEST(PoseGraph, FixesNodeZero) {
  Loop l = make_loop(true, false);
  l.graph.optimize();
  EXPECT_NEAR(l.graph.nodes()[0].x, 0.0, 1e-9);
  EXPECT_NEAR(l.graph.nodes()[0].theta, 0.0, 1e-9);
}

TEST(PoseGraph, DisabledEdgeIsLeftOut) {
  // A wrong closure switched off: the result is the graph without it, exactly.
  Loop good = make_loop(true, false), bad = make_loop(true, true);
  bool found = false;
  for (std::size_t i = 0; i < bad.graph.edges().size(); ++i)
    if (bad.graph.edges()[i].robust && bad.graph.edges()[i].from == 5) bad.graph.set_edge_enabled(i, false), found = true;
  ASSERT_TRUE(found);
  good.graph.optimize();
  bad.graph.optimize();
  EXPECT_NEAR(max_error(bad), max_error(good), 1e-6);
  EXPECT_NEAR(bad.graph.chi2(), good.graph.chi2(), 1e-6);
  EXPECT_THROW(bad.graph.set_edge_enabled(bad.graph.edges().size(), false), std::out_of_range);
}

}  // namespace
}  // namespace botlab
