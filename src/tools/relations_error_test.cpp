#include "tools/relations_error.hpp"

#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

namespace botlab {
namespace {

std::vector<TimedPose> random_walk(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> step(0.0, 0.3), turn(-0.4, 0.4);
  std::vector<TimedPose> t;
  Pose2D p;
  for (int i = 0; i < n; ++i) {
    t.push_back({1000000 + i * 200000LL, p});
    p = compose(p, {step(rng), 0.05 * turn(rng), turn(rng)});
  }
  return t;
}

std::vector<Relation> exact_relations(const std::vector<TimedPose>& t, int gap) {
  std::vector<Relation> r;
  for (std::size_t i = 0; i + gap < t.size(); ++i)
    r.push_back({t[i].utime, t[i + gap].utime, relative(t[i].pose, t[i + gap].pose), 0});
  return r;
}

TEST(RelationsError, ExactRelationsGiveZero) {
  const auto t = random_walk(50, 1);
  const auto e = relations_error(t, exact_relations(t, 3));
  EXPECT_EQ(e.used, 47);
  EXPECT_EQ(e.missing, 0);
  EXPECT_EQ(e.exact_stamps, 94);
  EXPECT_NEAR(e.trans_mean_m, 0.0, 1e-9);
  EXPECT_NEAR(e.rot_mean_deg, 0.0, 1e-9);
}

TEST(RelationsError, GlobalTransformDoesNotMatter) {
  auto t = random_walk(30, 2);
  const auto rels = exact_relations(t, 2);
  for (auto& p : t) p.pose = compose({5.0, -3.0, 1.0}, p.pose);
  const auto e = relations_error(t, rels);
  EXPECT_NEAR(e.trans_mean_m, 0.0, 1e-9);
  EXPECT_NEAR(e.rot_mean_deg, 0.0, 1e-9);
}

TEST(RelationsError, KnownPerturbationGivesKnownError) {
  // Straight line along x; the estimate stretches every step by 0.1 m and turns the last pose 2 deg.
  std::vector<TimedPose> truth, est;
  for (int i = 0; i < 4; ++i) {
    truth.push_back({i * 1000000LL, {1.0 * i, 0, 0}});
    est.push_back({i * 1000000LL, {1.1 * i, 0, i == 3 ? deg2rad(2.0) : 0.0}});
  }
  std::vector<Relation> rels = {{0, 1000000, {1, 0, 0}, 0}, {1000000, 3000000, {2, 0, 0}, 0}};
  const auto e = relations_error(est, rels);
  ASSERT_EQ(e.used, 2);
  EXPECT_NEAR(e.trans_mean_m, 0.15, 1e-9);  // errors 0.1 and 0.2
  EXPECT_NEAR(e.trans_std_m, 0.05, 1e-9);
  EXPECT_NEAR(e.trans_max_m, 0.2, 1e-9);
  EXPECT_NEAR(e.rot_mean_deg, 1.0, 1e-9);   // errors 0 and 2
  EXPECT_NEAR(e.rot_max_deg, 2.0, 1e-9);
}

TEST(RelationsError, InterpolatesBetweenPosesAndCountsMissing) {
  std::vector<TimedPose> t = {{0, {0, 0, 0}}, {100000, {1, 0, 0}}, {10100000, {2, 0, 0}}};
  std::vector<Relation> rels = {
      {50000, 100000, {0.5, 0, 0}, 0},   // 50 ms: interpolated between 0 and 100 ms
      {0, 1000000, {1.5, 0, 0}, 0},      // 1 s: in a 10 s gap -> missing
      {0, 20000000, {1, 0, 0}, 0}};      // after the end -> missing
  const auto e = relations_error(t, rels);
  EXPECT_EQ(e.used, 1);
  EXPECT_EQ(e.missing, 2);
  EXPECT_EQ(e.interpolated_stamps, 1);
  EXPECT_EQ(e.exact_stamps, 1);
  EXPECT_NEAR(e.trans_mean_m, 0.0, 1e-9);
  // Within the tolerance a stamp snaps to the pose.
  Pose2D p;
  bool exact = false;
  ASSERT_TRUE(trajectory_pose_at(t, 100400, {}, &p, &exact));
  EXPECT_TRUE(exact);
  EXPECT_DOUBLE_EQ(p.x, 1.0);
}

TEST(RelationsError, ParsesAndReportsBadLines) {
  const auto r = parse_relations("# c\n\n10.5 11.25 1 2 0 0 0 0.5\n", "x.rel");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].t1, 10500000);
  EXPECT_EQ(r[0].t2, 11250000);
  EXPECT_DOUBLE_EQ(r[0].rel.y, 2.0);
  EXPECT_EQ(r[0].line, 3);
  try {
    parse_relations("1 2 0 0 0 0 0 0\n1 2 3\n", "bad.rel");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.rel:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_relations("1 2 0 0 0 0 0 0 9\n", "x"), std::runtime_error);
  EXPECT_THROW(read_relations("/nonexistent/rel"), std::runtime_error);
}

TEST(RelationsError, IntelOdometryWhenPresent) {
  const std::string rel = std::string(BOTLAB_SHARED_DIR) + "/datasets/intel.relations";
  std::ifstream f(rel);
  if (!f) GTEST_SKIP() << rel << " missing";
  const auto rels = read_relations(rel);
  EXPECT_EQ(rels.size(), 2984u);
}

}  // namespace
}  // namespace botlab
