#include "slam/scan_matcher.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace botlab {
namespace {

// Axis-aligned wall segments of a synthetic room (8 m x 6 m) with a box and a partition, on 5 cm cell
// centres (SelfMatchReturnsIdentity moves them off).
struct Seg {
  double x0, y0, x1, y1;
};
const std::vector<Seg>& room() {
  static const std::vector<Seg> s = {
      {-4.025, -3.025, 4.025, -3.025}, {4.025, -3.025, 4.025, 3.025}, {4.025, 3.025, -4.025, 3.025},
      {-4.025, 3.025, -4.025, -3.025},  // outer walls
      {1.025, 1.025, 2.025, 1.025},     {2.025, 1.025, 2.025, 1.525}, {2.025, 1.525, 1.025, 1.525},
      {1.025, 1.525, 1.025, 1.025},     // a box
      {-2.025, -3.025, -2.025, 0.025},  // a partition
  };
  return s;
}

std::vector<Point2f> wall_points(double spacing) {
  std::vector<Point2f> pts;
  for (const auto& s : room()) {
    const double len = std::hypot(s.x1 - s.x0, s.y1 - s.y0);
    const int n = static_cast<int>(len / spacing);
    for (int i = 0; i <= n; ++i) {
      const double a = static_cast<double>(i) / n;
      pts.push_back({static_cast<float>(s.x0 + a * (s.x1 - s.x0)), static_cast<float>(s.y0 + a * (s.y1 - s.y0))});
    }
  }
  return pts;
}

// Ray cast against the segments: the end points of `beams` beams over 360 degrees, in the robot frame.
std::vector<Point2f> simulate_scan(const Pose2D& pose, int beams, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  std::vector<Point2f> out;
  for (int b = 0; b < beams; ++b) {
    const double a = -kPi + 2 * kPi * b / beams;
    const double dx = std::cos(pose.theta + a), dy = std::sin(pose.theta + a);
    double best = 1e9;
    for (const auto& s : room()) {
      // Solve pose + t d = s0 + u (s1 - s0).
      const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
      const double den = dx * ey - dy * ex;
      if (std::fabs(den) < 1e-12) continue;
      const double qx = s.x0 - pose.x, qy = s.y0 - pose.y;
      const double t = (qx * ey - qy * ex) / den, u = (qx * dy - qy * dx) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    if (best > 20) continue;
    const double r = best + (noise > 0 ? n(rng) : 0.0);
    out.push_back({static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a))});
  }
  return out;
}

TEST(ScanMatcher, ConvergesFromOffsetGuess) {
  const MatchGrid grid = MatchGrid::from_points(wall_points(0.01));
  const Pose2D truth{0.5, -0.7, 0.3};
  const auto scan = simulate_scan(truth, 180, 0.0, 1);
  ScanMatcher m;
  const Pose2D guess{truth.x + 0.2, truth.y + 0.15, truth.theta + deg2rad(5)};
  EXPECT_LT(ScanMatcher::score_at(scan, guess, grid), 0.5);
  const auto r = m.match(scan, guess, grid);
  EXPECT_LT(distance(r.pose, truth), 0.01) << r.pose.x << " " << r.pose.y;
  EXPECT_LT(std::fabs(rad2deg(angle_diff(r.pose.theta, truth.theta))), 0.5);
  EXPECT_GT(r.score, 0.9);
  EXPECT_GE(r.score, r.search_score - 1e-9);
}

TEST(ScanMatcher, ConvergesWithRangeNoiseFromSeveralPoses) {
  const MatchGrid grid = MatchGrid::from_points(wall_points(0.01));
  ScanMatcher m;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-3.0, 3.5), uy(-2.5, 2.5), ut(-kPi, kPi);
  for (int k = 0; k < 8; ++k) {
    const Pose2D truth{ux(rng), uy(rng), ut(rng)};
    if (truth.x < -1.8 && truth.x > -2.3) continue;  // inside the partition
    const auto scan = simulate_scan(truth, 180, 0.01, k);
    const Pose2D guess{truth.x - 0.2, truth.y + 0.15, wrap_angle(truth.theta - deg2rad(5))};
    const auto r = m.match(scan, guess, grid);
    EXPECT_LT(distance(r.pose, truth), 0.01) << "case " << k;
    EXPECT_LT(std::fabs(rad2deg(angle_diff(r.pose.theta, truth.theta))), 0.5) << "case " << k;
  }
}

// A cloud matched against a grid built from itself must come back at the identity (a bias here bends
// every graph edge): walls off the cell centres (shifted, rotated), a noisy ray-cast scan, a sparse one;
// started at the identity and at an offset within the search window.
TEST(ScanMatcher, SelfMatchReturnsIdentity) {
  std::vector<std::vector<Point2f>> clouds;
  // The room moved off the cell centres by 13 mm, turned by 0.1 rad, both.
  for (const auto& [shift, a] : std::vector<std::pair<double, double>>{{0.013, 0.0}, {0.0, 0.1}, {0.031, 0.35}}) {
    const double c = std::cos(a), s = std::sin(a);
    std::vector<Point2f> pts;
    for (const auto& p : wall_points(0.01))
      pts.push_back({static_cast<float>(c * p.x - s * p.y + shift), static_cast<float>(s * p.x + c * p.y - 0.7 * shift)});
    clouds.push_back(pts);
  }
  clouds.push_back(simulate_scan({0.31, -0.42, 0.2}, 360, 0.01, 3));
  clouds.push_back(simulate_scan({-1.07, 1.33, -1.1}, 180, 0.02, 4));
  ScanMatcher m;
  for (std::size_t k = 0; k < clouds.size(); ++k) {
    const MatchGrid grid = MatchGrid::from_points(clouds[k]);
    for (const Pose2D& guess : {Pose2D{0, 0, 0}, Pose2D{0.12, -0.08, 0.04}, Pose2D{-0.07, 0.1, -0.06}}) {
      const auto r = m.match(clouds[k], guess, grid);
      EXPECT_LT(std::hypot(r.pose.x, r.pose.y), 0.001) << "cloud " << k << " guess " << guess.x << ": " << r.pose.x
                                                       << " " << r.pose.y << " " << r.pose.theta;
      EXPECT_LT(std::fabs(r.pose.theta), 1e-4) << "cloud " << k << " guess " << guess.x << ": " << r.pose.theta;
    }
  }
}

// A straight wall off the cell centres: the surfels sit on it (not on their cells' centres), their
// normals across it, and the likelihood is exp(-d^2 / 2 sigma^2) of the distance to the wall itself.
TEST(MatchGrid, SurfelsAndLikelihoodFollowThePointsNotTheCells) {
  std::vector<Point2f> wall;
  for (int i = 0; i <= 200; ++i) wall.push_back({static_cast<float>(-1.0 + 0.01 * i), 0.013f});
  const MatchGrid grid = MatchGrid::from_points(wall);  // 5 cm cells, sigma 0.1 m
  for (const double x : {-0.51, 0.0, 0.237}) {
    const MatchGrid::Surfel* sf = grid.nearest_surfel(x, 0.05);
    ASSERT_NE(sf, nullptr);
    EXPECT_NEAR(sf->my, 0.013, 1e-5);
    EXPECT_TRUE(sf->line);
    EXPECT_NEAR(std::fabs(sf->ny), 1.0, 1e-6);
    EXPECT_NEAR(grid.likelihood(x, 0.013), 1.0, 1e-6);
    EXPECT_NEAR(grid.likelihood(x, 0.113), std::exp(-0.5), 1e-4);
    EXPECT_NEAR(grid.likelihood(x, -0.087), std::exp(-0.5), 1e-4);  // symmetric about the wall
  }
  EXPECT_EQ(grid.nearest_surfel(0.0, 1.5), nullptr);  // outside the grid
  EXPECT_EQ(grid.likelihood(0.0, 1.5), 0.0f);
  // Past the wall's end the distance is to the end, not to the wall's line.
  EXPECT_LT(grid.likelihood(1.2, 0.013), std::exp(-0.5));
}

TEST(ScanMatcher, WrongMapScoresLow) {
  const MatchGrid grid = MatchGrid::from_points(wall_points(0.01));
  // A scan of a 1 m circle does not fit the room anywhere near the guess.
  std::vector<Point2f> circle;
  for (int i = 0; i < 90; ++i) circle.push_back({std::cos(i * 0.07f), std::sin(i * 0.07f)});
  ScanMatcher m;
  const auto r = m.match(circle, {0, 0, 0}, grid);
  EXPECT_LT(r.score, 0.4);
}

TEST(ScanMatcher, EmptyInputsReturnGuess) {
  ScanMatcher m;
  const auto r = m.match({}, {1, 2, 0.5}, MatchGrid::from_points(wall_points(0.05)));
  EXPECT_DOUBLE_EQ(r.pose.x, 1.0);
  EXPECT_EQ(r.score, 0.0);
  const auto r2 = m.match(wall_points(0.5), {1, 2, 0.5}, MatchGrid());
  EXPECT_DOUBLE_EQ(r2.pose.y, 2.0);
}

TEST(ScanMatcher, EndPointsFromRays) {
  std::vector<ScanRay> rays(4);
  rays[0] = {0, 0, 1, 0, 2.0f};
  rays[1] = {0.1f, 0, 0, 1, 1.0f};
  rays[2] = {0, 0, 1, 0, 0.0f};   // no return
  rays[3] = {0, 0, 1, 0, 30.0f};  // beyond max range
  std::vector<Point2f> pts;
  scan_end_points(rays, 0.1f, 20.0f, 1, &pts);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_FLOAT_EQ(pts[0].x, 2.0f);
  EXPECT_FLOAT_EQ(pts[1].x, 0.1f);
  EXPECT_FLOAT_EQ(pts[1].y, 1.0f);
}


// Two look-alike places 1 m apart, the far one a slightly better fit (the near copy lacks a fifth of its
// points): without a prior the search takes the far one, with a motion prior (ScanMatchParams::prior_*)
// the one near the guess.
TEST(ScanMatcher, MotionPriorPrefersTheLookAlikeNearTheGuess) {
  std::vector<Point2f> pattern;
  for (int i = 0; i <= 20; ++i) {
    pattern.push_back({static_cast<float>(0.025 * i), 0.0f});   // an L: 0.5 m along x
    pattern.push_back({0.0f, static_cast<float>(0.025 * i)});   // and 0.5 m along y
  }
  std::vector<Point2f> map_points;
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    if (k % 5 != 0) map_points.push_back(pattern[k]);                           // near copy, incomplete
    map_points.push_back({pattern[k].x + 1.0f, pattern[k].y});                  // far copy, complete
  }
  const MatchGrid grid = MatchGrid::from_points(map_points, {0.025, 0.05f, 0.5f, 1.0});
  ScanMatchParams p;
  p.window_xy_m = 1.5;
  p.window_theta_rad = 0.1;
  p.refine = false;
  const Pose2D guess{0.1, 0.0, 0.0};
  const ScanMatchResult free = ScanMatcher(p).match(pattern, guess, grid);
  EXPECT_NEAR(free.pose.x, 1.0, 0.03);
  p.prior_sigma_xy_m = 0.3;
  p.prior_sigma_theta_rad = 0.2;
  ScanMatcher with_prior(p);
  const ScanMatchResult near = with_prior.match(pattern, guess, grid);
  EXPECT_NEAR(near.pose.x, 0.0, 0.03);
  EXPECT_NEAR(near.pose.y, 0.0, 0.03);
  EXPECT_LT(near.score, free.score);  // the score stays the plain fit
  EXPECT_NEAR(with_prior.prior_factor(guess, guess), 1.0, 1e-12);
  EXPECT_NEAR(with_prior.prior_factor({0.4, 0.0, 0.0}, guess), std::exp(-0.5), 1e-9);
  EXPECT_NEAR(ScanMatcher().prior_factor({5.0, 5.0, 3.0}, guess), 1.0, 1e-12);  // no prior by default
}

}  // namespace
}  // namespace botlab
