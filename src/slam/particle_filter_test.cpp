#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>

#include "slam/mcl_test_world.hpp"
#include "slam/particle_filter.hpp"

using namespace botlab;
using namespace botlab::mcltest;

TEST(LowVarianceResample, CountsStayWithinOneOfNTimesTheWeight) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n : {10, 100, 1000}) {
    for (int m : {7, 100, 1000}) {
      std::vector<double> w(n);
      double sum = 0;
      for (double& x : w) sum += (x = std::pow(u(rng), 3));
      for (double& x : w) x /= sum;
      std::vector<int> idx;
      low_variance_resample(w, m, u(rng) / m, &idx);
      ASSERT_EQ(static_cast<int>(idx.size()), m);
      std::vector<int> count(n, 0);
      for (int i : idx) ++count[i];
      for (int i = 0; i < n; ++i) EXPECT_LE(std::fabs(count[i] - m * w[i]), 1.0 + 1e-9) << n << " " << m << " " << i;
    }
  }
}

namespace {
struct RunStats {
  double mean_pos = 0, max_pos = 0, mean_head = 0;
  int first_good = -1;   // first scan from which every error stays within 10 cm and 5 degrees
  int scans = 0;
};

// Drives the loop of the test room for `scans` scans (5 Hz) and localizes with `pf`; errors are
// counted from scan `skip` on.
RunStats run(ParticleFilter& pf, int scans, int skip, uint32_t seed) {
  const auto boxes = room();
  std::mt19937 rng(seed);
  Odometry odo(seed + 1);
  RunStats s;
  int counted = 0;
  for (int k = 0; k < scans; ++k) {
    const double t0 = 0.2 * k, t1 = t0 + 0.2;
    const Pose2D o0 = odo.at(truth_at, t0), o1 = odo.at(truth_at, t1);
    const LaserScan scan = simulate_scan(boxes, truth_at, t0, {}, rng);
    const Pose2D est = pf.update(scan, o0, o1);
    const Pose2D truth = truth_at(t1);
    const double pe = distance(est, truth), he = std::fabs(angle_diff(est.theta, truth.theta));
    const bool good = pe < 0.1 && he < deg2rad(5);
    if (!good) s.first_good = -1;
    else if (s.first_good < 0) s.first_good = k;
    if (k < skip) continue;
    s.mean_pos += pe, s.mean_head += he, s.max_pos = std::max(s.max_pos, pe);
    ++counted;
  }
  s.mean_pos /= counted, s.mean_head /= counted;
  s.scans = scans;
  std::printf("  %d scans: mean position error %.4f m, max %.4f m, mean heading error %.3f deg; "
              "within 10 cm / 5 deg from scan %d on\n",
              scans, s.mean_pos, s.max_pos, rad2deg(s.mean_head), s.first_good);
  return s;
}
}  // namespace

TEST(ParticleFilter, TracksTheRobotInTheTestRoom) {
  ParticleFilter pf;
  pf.set_map(room_map(room()));
  pf.initialize_at(truth_at(0.0));
  const RunStats s = run(pf, 150, 3, 21);
  RecordProperty("mean_pos_m", std::to_string(s.mean_pos));
  EXPECT_LT(s.mean_pos, 0.03);
  EXPECT_LT(s.max_pos, 0.10);
  EXPECT_LT(s.mean_head, deg2rad(1.5));
  EXPECT_GE(s.first_good, 0);
  EXPECT_GT(pf.quality().best_log_likelihood_per_beam, pf.params().lost_log_likelihood_per_beam);
  EXPECT_FALSE(pf.quality().lost);
}

TEST(ParticleFilter, SameSeedSameEstimates) {
  ParticleFilterParams p;
  p.num_particles = 200;
  ParticleFilter a(p), b(p);
  a.set_map(room_map(room()));
  b.set_map(room_map(room()));
  a.initialize_at(truth_at(0.0));
  b.initialize_at(truth_at(0.0));
  const RunStats sa = run(a, 20, 0, 5), sb = run(b, 20, 0, 5);
  EXPECT_EQ(sa.mean_pos, sb.mean_pos);
  EXPECT_EQ(a.estimate().x, b.estimate().x);
}

// Kidnapped start: the filter is told the robot is 1 m and 90 degrees away from where it is.
constexpr int kKidnapRecoveryScans = 30;  // 6 s at 5 Hz
TEST(ParticleFilter, RecoversFromAKidnappedStartWithInjection) {
  ParticleFilterParams p;
  p.inject = true;
  ParticleFilter pf(p);
  pf.set_map(room_map(room()));
  const Pose2D t0 = truth_at(0.0);
  pf.initialize_at({t0.x - 1.0 * std::sin(t0.theta), t0.y + 1.0 * std::cos(t0.theta), wrap_angle(t0.theta + kPi / 2)});
  const RunStats s = run(pf, 120, 0, 31);
  EXPECT_GE(s.first_good, 0) << "never recovered";
  EXPECT_LE(s.first_good, kKidnapRecoveryScans);
  EXPECT_FALSE(pf.quality().lost);
}

TEST(ParticleFilter, WithoutInjectionAKidnappedStartStaysLost) {
  ParticleFilter pf;  // inject = false by default
  pf.set_map(room_map(room()));
  const Pose2D t0 = truth_at(0.0);
  pf.initialize_at({t0.x - 1.0 * std::sin(t0.theta), t0.y + 1.0 * std::cos(t0.theta), wrap_angle(t0.theta + kPi / 2)});
  const RunStats s = run(pf, 40, 0, 31);
  EXPECT_LT(s.first_good, 0);
  EXPECT_TRUE(pf.quality().lost);
}

TEST(ParticleFilter, GlobalInitializationFindsTheRobot) {
  ParticleFilterParams p;
  p.inject = true;
  ParticleFilter pf(p);
  pf.set_map(room_map(room()));
  ASSERT_TRUE(pf.initialize_global());
  EXPECT_EQ(static_cast<int>(pf.particles().size()), p.global_num_particles);
  const RunStats s = run(pf, 60, 0, 41);
  // KLD sampling brought the count from the global start down within its bounds.
  EXPECT_LE(static_cast<int>(pf.particles().size()), p.kld.max_particles);
  EXPECT_GE(static_cast<int>(pf.particles().size()), p.kld.min_particles);
  EXPECT_GE(s.first_good, 0);
  EXPECT_LE(s.first_good, 30);
}

TEST(ParticleFilter, StationaryRobotKeepsItsParticles) {
  ParticleFilterParams p;
  p.num_particles = 100;
  ParticleFilter pf(p);
  const auto boxes = room();
  pf.set_map(room_map(boxes));
  const Pose2D x{0.5, 1.5, 0.2};
  pf.initialize_at(x);
  std::mt19937 rng(1);
  const auto at = [&](double) { return x; };
  pf.update(simulate_scan(boxes, at, 0.0, {}, rng), {}, {});  // first scan: weighted
  EXPECT_TRUE(pf.quality().updated);
  const auto before = pf.particles();
  for (int k = 1; k < 5; ++k) pf.update(simulate_scan(boxes, at, 0.2 * k, {}, rng), {}, {});
  EXPECT_FALSE(pf.quality().updated);
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(pf.particles()[i].pose.x, before[i].pose.x);
}

TEST(ParticleFilter, WithoutObstaclesTheCloudFollowsOdometry) {
  // SLAM's first scan: the map is still empty, so particles only move with odometry.
  ParticleFilterParams p;
  p.num_particles = 50;
  p.action.wide_fraction = 0.0;  // as full SLAM runs it (SlamSystem): the unweighted cloud's estimate is one particle's
  p.init_sigma_xy_m = 0.0;
  p.init_sigma_theta_rad = 0.0;
  ParticleFilter pf(p);
  pf.update_map(OccupancyGrid::centered(10.0, 10.0, 0.05));
  pf.initialize_at({});
  LaserScan empty;
  pf.update(empty, {}, {});
  const Pose2D e = pf.update(empty, {0.1, 0, 0}, {0.2, 0, 0});
  EXPECT_FALSE(pf.quality().updated);
  EXPECT_NEAR(e.x, 0.2, 0.02);
  for (const Particle& q : pf.particles()) EXPECT_NEAR(q.parent_pose.x, 0.0, 1e-12);
}

TEST(ParticleFilter, ParticlesMoveByTheSecondOdometryWhenItHasTwoReadings) {
  ParticleFilterParams p;
  p.num_particles = 200;
  p.action.wide_fraction = 0.0;
  p.init_sigma_xy_m = 0.0;
  p.init_sigma_theta_rad = 0.0;
  ParticleFilter pf(p);
  pf.initialize_at({});
  const auto mean_step = [&] {  // how far the particles moved in the last prediction
    double sum = 0;
    for (const Particle& q : pf.particles()) sum += distance(q.pose, q.parent_pose);
    return sum / static_cast<double>(pf.particles().size());
  };
  // The second odometry has its own frame: only its motion between readings counts.
  const Pose2D m0{10.0, -4.0, kPi / 2}, m1{10.0, -3.5, kPi / 2};  // 0.5 m forward
  EXPECT_FALSE(pf.predict({}, &m0));  // the first readings are the references
  EXPECT_TRUE(pf.predict({1.0, 0, 0}, &m1));  // the wheels say 1 m
  EXPECT_NEAR(mean_step(), 0.5, 0.02);
  // Without a second reading the odometry moves them; the next second reading is a new reference.
  EXPECT_TRUE(pf.predict({2.0, 0, 0}));
  EXPECT_NEAR(mean_step(), 1.0, 0.03);
  const Pose2D m2{0.0, 0.0, 0.0}, m3{0.2, 0.0, 0.0};
  EXPECT_TRUE(pf.predict({3.0, 0, 0}, &m2));
  EXPECT_NEAR(mean_step(), 1.0, 0.03);
  // Wheels that stood still while the second odometry moved: motion.
  EXPECT_TRUE(pf.predict({3.0, 0, 0}, &m3));
  EXPECT_NEAR(mean_step(), 0.2, 0.01);
}

TEST(ParticleFilter, TransformMovesTheWholeCloudRigidly) {
  // Full SLAM's loop closure moves the map frame: every particle and the estimate follow, and the cloud's
  // shape (the poses relative to each other) and the weights stay.
  ParticleFilterParams p;
  p.num_particles = 40;
  ParticleFilter pf(p);
  pf.initialize_at({1.0, 2.0, 0.5});
  const auto before = pf.particles();
  const Pose2D est = pf.estimate();
  const Pose2D t{0.3, -0.2, 0.1};
  pf.transform_particles(t);
  ASSERT_EQ(pf.particles().size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    const Pose2D want = compose(t, before[i].pose), want_parent = compose(t, before[i].parent_pose);
    EXPECT_NEAR(pf.particles()[i].pose.x, want.x, 1e-12);
    EXPECT_NEAR(pf.particles()[i].pose.y, want.y, 1e-12);
    EXPECT_NEAR(angle_diff(pf.particles()[i].pose.theta, want.theta), 0.0, 1e-12);
    EXPECT_NEAR(pf.particles()[i].parent_pose.x, want_parent.x, 1e-12);
    EXPECT_EQ(pf.particles()[i].weight, before[i].weight);
    const Pose2D r0 = relative(before[0].pose, before[i].pose), r1 = relative(pf.particles()[0].pose, pf.particles()[i].pose);
    EXPECT_NEAR(r0.x, r1.x, 1e-9);
    EXPECT_NEAR(r0.y, r1.y, 1e-9);
  }
  EXPECT_NEAR(distance(pf.estimate(), compose(t, est)), 0.0, 1e-12);
  // Its inverse brings it back.
  pf.transform_particles(inverse(t));
  EXPECT_NEAR(distance(pf.particles()[3].pose, before[3].pose), 0.0, 1e-9);
}

TEST(KldSampling, BoundMatchesFoxsFormula) {
  // Fox 2003 eq. (8) by hand for epsilon = 0.01, z = 2.326 (delta = 0.01).
  EXPECT_EQ(kld_sample_bound(0, 0.01, 2.326), 1);
  EXPECT_EQ(kld_sample_bound(1, 0.01, 2.326), 1);
  EXPECT_EQ(kld_sample_bound(2, 0.01, 2.326), 330);
  EXPECT_EQ(kld_sample_bound(10, 0.01, 2.326), 1085);
  EXPECT_EQ(kld_sample_bound(100, 0.01, 2.326), 6733);
  // More bins or a tighter bound: more samples.
  for (int k = 2; k < 200; ++k) EXPECT_GT(kld_sample_bound(k + 1, 0.01, 2.326), kld_sample_bound(k, 0.01, 2.326));
  EXPECT_GT(kld_sample_bound(10, 0.005, 2.326), kld_sample_bound(10, 0.01, 2.326));
}

TEST(KldSampling, RefusesBoundsOutOfOrder) {
  ParticleFilterParams p;
  p.kld.min_particles = 600;
  p.kld.max_particles = 500;
  EXPECT_THROW(ParticleFilter{p}, std::invalid_argument);
  p.kld.enabled = false;  // a fixed count ignores them
  EXPECT_NO_THROW(ParticleFilter{p});
}

namespace {
// Every update resamples (ESS threshold 1), so the count is KLD's.
struct KldStep {
  std::size_t count = 0;
  int bins = 0;
  Pose2D estimate;
};
KldStep kld_step(double sigma_xy_m, double sigma_theta_rad, uint32_t seed) {
  // One scan of a cloud drawn around the truth with the given spread.
  ParticleFilterParams p;
  p.seed = seed;
  p.resample_ess_fraction = 1.0;
  p.init_sigma_xy_m = sigma_xy_m;
  p.init_sigma_theta_rad = sigma_theta_rad;
  ParticleFilter pf(p);
  const auto boxes = room();
  pf.set_map(room_map(boxes));
  pf.initialize_at(truth_at(0.0));
  std::mt19937 rng(seed);
  // The first scan is weighted and resampled; the count comes from the bins of the initial cloud.
  pf.update(simulate_scan(boxes, truth_at, 0.0, {}, rng), truth_at(0.0), truth_at(0.2));
  EXPECT_TRUE(pf.quality().resampled);
  return {pf.particles().size(), pf.quality().kld_bins, pf.estimate()};
}
}  // namespace

TEST(KldSampling, CountGrowsWithTheSpreadAndStaysWithinTheBounds) {
  const KldSamplingParams k;
  const KldStep tight = kld_step(0.01, 0.01, 3), wide = kld_step(1.0, 0.5, 3);
  std::printf("  tight cloud: %d bins, %zu particles; wide cloud: %d bins, %zu particles\n", tight.bins, tight.count,
              wide.bins, wide.count);
  EXPECT_GT(wide.bins, 4 * tight.bins);
  EXPECT_GT(wide.count, 2 * tight.count);
  // A cloud of a few cm fills a bin or a few (up to 8 at a corner of the histogram); the metre-wide one
  // asks for more than the most and gets the most.
  EXPECT_LE(static_cast<int>(tight.count), kld_sample_bound(8, k.epsilon, k.z));
  EXPECT_EQ(static_cast<int>(wide.count), k.max_particles);
  EXPECT_GE(static_cast<int>(tight.count), k.min_particles);
}

TEST(KldSampling, CountShrinksAsTheCloudConcentrates) {
  // Started 1 m wide, the cloud converges on the robot and the count comes down to the fewest.
  ParticleFilterParams p;
  p.init_sigma_xy_m = 0.5;
  p.init_sigma_theta_rad = 0.3;
  ParticleFilter pf(p);
  const auto boxes = room();
  pf.set_map(room_map(boxes));
  pf.initialize_at(truth_at(0.0));
  std::mt19937 rng(7);
  Odometry odo(8);
  std::size_t first_resampled = 0, most = 0, least = std::numeric_limits<std::size_t>::max();
  for (int k = 0; k < 60; ++k) {
    const double t0 = 0.2 * k, t1 = t0 + 0.2;
    pf.update(simulate_scan(boxes, truth_at, t0, {}, rng), odo.at(truth_at, t0), odo.at(truth_at, t1));
    if (!pf.quality().resampled) continue;
    const std::size_t n = pf.particles().size();
    if (first_resampled == 0) first_resampled = n;
    most = std::max(most, n), least = std::min(least, n);
  }
  std::printf("  first resampling %zu particles, then %zu..%zu, last %zu\n", first_resampled, least, most,
              pf.particles().size());
  EXPECT_GT(first_resampled, 2 * static_cast<std::size_t>(p.kld.min_particles));
  // A converged cloud a few cm wide straddles at most a few bins (8 at a corner of the histogram).
  EXPECT_LE(pf.particles().size(), static_cast<std::size_t>(kld_sample_bound(8, p.kld.epsilon, p.kld.z)));
  EXPECT_LT(pf.particles().size(), first_resampled / 4);
  EXPECT_LE(most, static_cast<std::size_t>(p.kld.max_particles));
  EXPECT_GE(least, static_cast<std::size_t>(p.kld.min_particles));
  EXPECT_LT(distance(pf.estimate(), truth_at(0.2 * 60)), 0.05);
}

TEST(KldSampling, SameSeedSameCountsAndEstimates) {
  const KldStep a = kld_step(1.0, 0.5, 9), b = kld_step(1.0, 0.5, 9);
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.bins, b.bins);
  EXPECT_EQ(a.estimate.x, b.estimate.x);
  EXPECT_EQ(a.estimate.theta, b.estimate.theta);
}
