#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "slam/action_model.hpp"

using namespace botlab;

namespace {
struct Stats {
  double mean = 0, sd = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / (v.size() - 1));
  return s;
}
}  // namespace

TEST(ActionModel, DecomposesMotionAsInTable56) {
  const OdometryMotion m = decompose_odometry({1, 1, 0.2}, {1.3, 1.4, 0.9}, {});
  EXPECT_TRUE(m.moved);
  EXPECT_NEAR(m.trans, 0.5, 1e-12);
  EXPECT_NEAR(m.rot1, std::atan2(0.4, 0.3) - 0.2, 1e-12);
  EXPECT_NEAR(m.rot2, 0.9 - 0.2 - m.rot1, 1e-12);
}

TEST(ActionModel, SampleMeanAndSpreadMatchTheClosedForm) {
  ActionModelParams p;
  p.alpha1 = 0.05, p.alpha2 = 0.1, p.alpha3 = 0.02, p.alpha4 = 0.01;
  p.wide_fraction = 0.0;  // the book's single Gaussian
  ActionModel model(p);
  const Pose2D prev{0.5, -0.2, 0.3}, cur{0.8, 0.0, 0.9};
  ASSERT_TRUE(model.set_motion(prev, cur));
  const OdometryMotion m = model.motion();
  const double r1 = m.rot1, t = m.trans, r2 = m.rot2;
  const double sd_r1 = std::sqrt(p.alpha1 * r1 * r1 + p.alpha2 * t * t);
  const double sd_t = std::sqrt(p.alpha3 * t * t + p.alpha4 * (r1 * r1 + r2 * r2));
  const double sd_r2 = std::sqrt(p.alpha1 * r2 * r2 + p.alpha2 * t * t);
  EXPECT_NEAR(model.sigma_rot1(), sd_r1, 1e-12);
  EXPECT_NEAR(model.sigma_trans(), sd_t, 1e-12);
  EXPECT_NEAR(model.sigma_rot2(), sd_r2, 1e-12);

  // Sample from another pose; recover each sample's rot1, trans, rot2 and compare moments.
  const Pose2D start{-2.0, 3.0, -1.0};
  std::mt19937 rng(42);
  std::vector<double> s_r1, s_t, s_r2, s_x, s_y;
  ActionModelParams exact;
  exact.min_trans_for_direction_m = 0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const Pose2D x = model.sample(start, rng);
    const OdometryMotion d = decompose_odometry(start, x, exact);
    s_r1.push_back(d.rot1);
    s_t.push_back(d.trans);
    s_r2.push_back(d.rot2);
    s_x.push_back(x.x);
    s_y.push_back(x.y);
  }
  const Stats a = stats(s_r1), b = stats(s_t), c = stats(s_r2);
  const double tol = 4.0 / std::sqrt(double(n));  // 4 standard errors (relative)
  EXPECT_NEAR(a.mean, r1, 4 * sd_r1 / std::sqrt(double(n)));
  EXPECT_NEAR(b.mean, t, 4 * sd_t / std::sqrt(double(n)));
  EXPECT_NEAR(c.mean, r2, 4 * sd_r2 / std::sqrt(double(n)));
  EXPECT_NEAR(a.sd / sd_r1, 1.0, 3 * tol);
  EXPECT_NEAR(b.sd / sd_t, 1.0, 3 * tol);
  EXPECT_NEAR(c.sd / sd_r2, 1.0, 3 * tol);
  // The mean position is close to the noise-free motion applied to the start (small noise).
  const Pose2D expected = compose(start, relative(prev, cur));
  EXPECT_NEAR(stats(s_x).mean, expected.x, 0.02);
  EXPECT_NEAR(stats(s_y).mean, expected.y, 0.02);
}

TEST(ActionModel, NoMotionGivesNoSpread) {
  ActionModel model;
  const Pose2D odom{1.0, 2.0, 0.5};
  EXPECT_FALSE(model.set_motion(odom, odom));
  EXPECT_FALSE(model.set_motion(odom, {1.0005, 2.0, 0.5005}));  // below the thresholds
  std::mt19937 rng(1);
  const Pose2D x{3, 4, -2};
  for (int i = 0; i < 100; ++i) {
    const Pose2D y = model.sample(x, rng);
    EXPECT_EQ(y.x, x.x);
    EXPECT_EQ(y.y, x.y);
    EXPECT_EQ(y.theta, x.theta);
  }
}

TEST(ActionModel, DrivingBackwardsIsANegativeTranslation) {
  ActionModel model;
  const Pose2D prev{0, 0, 0.3};
  const Pose2D cur = compose(prev, {-0.1, 0.005, 0.02});  // backing up 10 cm, turning a little
  ASSERT_TRUE(model.set_motion(prev, cur));
  EXPECT_LT(model.motion().trans, -0.09);
  EXPECT_LT(std::fabs(model.motion().rot1), 0.1);
  EXPECT_LT(std::fabs(model.motion().rot2), 0.1);
  // The spread stays that of a 10 cm move (a rot1 of ~pi would have blown up alpha1 * rot1^2).
  EXPECT_LT(model.sigma_rot1(), 1.5 * std::sqrt(model.params().alpha2) * 0.1);
  std::mt19937 rng(3);
  double mx = 0, my = 0, mt = 0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    const Pose2D x = model.sample(prev, rng);
    mx += x.x / n, my += x.y / n, mt += x.theta / n;
  }
  EXPECT_NEAR(mx, cur.x, 0.003);
  EXPECT_NEAR(my, cur.y, 0.003);
  EXPECT_NEAR(mt, cur.theta, 0.003);
}

TEST(ActionModel, TurnInPlaceSpreadsHeadingNotPosition) {
  ActionModelParams p;
  p.alpha4 = 0.001;  // little translation noise from rotation: a spread of position would show
  p.wide_fraction = 0.0;  // the heading's spread as alpha1 gives it
  ActionModel model(p);
  ASSERT_TRUE(model.set_motion({0, 0, 0}, {0, 0, 0.5}));
  EXPECT_NEAR(model.motion().rot1, 0.0, 1e-12);
  EXPECT_NEAR(model.motion().rot2, 0.5, 1e-12);
  std::mt19937 rng(5);
  std::vector<double> th, x;
  for (int i = 0; i < 10000; ++i) {
    const Pose2D s = model.sample({0, 0, 0}, rng);
    th.push_back(s.theta);
    x.push_back(std::hypot(s.x, s.y));
  }
  EXPECT_NEAR(stats(th).mean, 0.5, 0.005);
  EXPECT_NEAR(stats(th).sd, std::sqrt(model.params().alpha1) * 0.5, 0.005);
  EXPECT_LT(stats(x).mean, 0.05);
}

TEST(ActionModel, SameSeedSameSamples) {
  ActionModel model;
  model.set_motion({0, 0, 0}, {0.1, 0.02, 0.1});
  std::mt19937 a(9), b(9);
  for (int i = 0; i < 10; ++i) {
    const Pose2D x = model.sample({}, a), y = model.sample({}, b);
    EXPECT_EQ(x.x, y.x);
    EXPECT_EQ(x.theta, y.theta);
  }
}

TEST(ActionModel, WideShareGivesHeavyTailsAroundTheSameMean) {
  // A share f of the samples with the standard deviations times k: variance (1 - f + f k^2) sigma^2, and
  // far more samples beyond 3 sigma than a Gaussian's 0.27%.
  ActionModelParams p;
  p.alpha1 = 0.0, p.alpha2 = 0.0, p.alpha4 = 0.0, p.alpha3 = 0.01;
  p.wide_fraction = 0.2;
  p.wide_sigma_scale = 4.0;
  ActionModel model(p);
  ASSERT_TRUE(model.set_motion({0, 0, 0}, {0.5, 0, 0}));
  const double sigma = model.sigma_trans();
  ASSERT_NEAR(sigma, 0.05, 1e-12);
  std::mt19937 rng(17);
  std::vector<double> t;
  int beyond = 0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const double x = model.sample({}, rng).x;
    t.push_back(x);
    beyond += std::fabs(x - 0.5) > 3 * sigma ? 1 : 0;
  }
  const double want_sd = sigma * std::sqrt(1 - p.wide_fraction + p.wide_fraction * p.wide_sigma_scale * p.wide_sigma_scale);
  EXPECT_NEAR(stats(t).mean, 0.5, 4 * want_sd / std::sqrt(double(n)));
  EXPECT_NEAR(stats(t).sd / want_sd, 1.0, 0.02);
  // Wide samples beyond 3 sigma = beyond 0.75 of their own sigma: 45% of them, 9% of all.
  EXPECT_GT(beyond, n / 20);
  EXPECT_LT(beyond, n / 7);
}
