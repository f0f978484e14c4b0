#include "mbot/motion_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>

namespace botlab {
namespace {

// A tiny kinematic world: a unicycle that applies each command exactly, integrated in 1 ms steps; the
// controller runs at `rate_hz` and gets poses at `pose_hz`, each stamped with the time it holds for and
// delivered `latency_s` later (a slow link).
struct RunConfig {
  double rate_hz = 25.0;
  double pose_hz = 10.0;
  double latency_s = 0.0;
  double max_time_s = 60.0;
  Pose2D start;
};

struct RunResult {
  Pose2D final_pose;
  double time_s = 0.0;
  bool reached = false;
  double max_v = 0, max_abs_w = 0, max_accel = 0, max_decel = 0, max_ang_accel = 0;
  double max_cross_track = 0;      // largest distance from the path polyline
  int stops_before_goal = 0;       // control steps with v == 0 while still far from the goal
  std::vector<Pose2D> trace;
};

double distance_to_polyline(const Pose2D& p, const std::vector<Pose2D>& path) {
  double best = 1e18;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double dx = path[i + 1].x - path[i].x, dy = path[i + 1].y - path[i].y;
    const double l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((p.x - path[i].x) * dx + (p.y - path[i].y) * dy) / l2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    best = std::min(best, std::hypot(p.x - path[i].x - t * dx, p.y - path[i].y - t * dy));
  }
  return best;
}

RunResult run(MotionController& c, const std::vector<Pose2D>& path, const RunConfig& cfg) {
  RunResult r;
  c.set_path(path);
  Pose2D pose = cfg.start;
  const int64_t t0 = 1'000'000'000;
  const int64_t ctrl_us = static_cast<int64_t>(1e6 / cfg.rate_hz);
  const int64_t pose_us = static_cast<int64_t>(1e6 / cfg.pose_hz);
  const int64_t lat_us = static_cast<int64_t>(cfg.latency_s * 1e6);
  std::deque<TimedPose> in_flight;
  double v = 0, w = 0, prev_v = 0, prev_w = 0;
  int reached_steps = 0;
  for (int64_t t = t0; t < t0 + static_cast<int64_t>(cfg.max_time_s * 1e6); t += 1000) {
    if ((t - t0) % pose_us == 0) in_flight.push_back({t, pose});
    while (!in_flight.empty() && in_flight.front().utime + lat_us <= t) {
      c.set_pose(in_flight.front());
      in_flight.pop_front();
    }
    if ((t - t0) % ctrl_us == 0) {
      const ControllerOutput out = c.step(t);
      v = out.v;
      w = out.w;
      const double dt = ctrl_us * 1e-6;
      r.max_v = std::max(r.max_v, std::fabs(v));
      r.max_abs_w = std::max(r.max_abs_w, std::fabs(w));
      r.max_accel = std::max(r.max_accel, (v - prev_v) / dt);
      r.max_decel = std::max(r.max_decel, (prev_v - v) / dt);
      r.max_ang_accel = std::max(r.max_ang_accel, std::fabs(w - prev_w) / dt);
      prev_v = v;
      prev_w = w;
      r.max_cross_track = std::max(r.max_cross_track, distance_to_polyline(pose, path));
      if (v == 0.0 && distance(pose, path.back()) > 0.2 && out.mode == ControllerMode::kTurning) ++r.stops_before_goal;
      r.trace.push_back(pose);
      // Done once reached and stopped for half a second.
      reached_steps = (c.reached() && v == 0.0 && w == 0.0) ? reached_steps + 1 : 0;
      if (reached_steps * dt >= 0.5) {
        r.reached = true;
        break;
      }
    }
    pose = unicycle_step(pose, v, w, 1e-3);
    r.time_s = (t - t0) * 1e-6;
  }
  r.final_pose = pose;
  return r;
}

void expect_limits(const RunResult& r, const ControllerParams& p, double dt) {
  const double eps = 1e-6 / dt;
  EXPECT_LE(r.max_v, p.max_v + 1e-9);
  EXPECT_LE(r.max_abs_w, p.max_w + 1e-9);
  EXPECT_LE(r.max_accel, p.max_accel + eps);
  EXPECT_LE(r.max_decel, std::max(p.max_decel, p.stop_decel) + eps);
  EXPECT_LE(r.max_ang_accel, p.max_ang_accel + eps);
}

TEST(MotionController, StraightPathStopsWithinToleranceWithoutOvershoot) {
  ControllerParams p;
  MotionController c(p);
  const std::vector<Pose2D> path{{0, 0, 0}, {2.0, 0, 0}};
  const RunResult r = run(c, path, {});
  ASSERT_TRUE(r.reached);
  EXPECT_LE(distance(r.final_pose, path.back()), p.goal_tolerance_m);
  // Never past the goal by more than the tolerance.
  double max_x = 0;
  for (const Pose2D& q : r.trace) max_x = std::max(max_x, q.x);
  EXPECT_LE(max_x, 2.0 + p.goal_tolerance_m);
  EXPECT_LT(r.max_cross_track, 0.01);
  EXPECT_GT(r.max_v, 0.9 * p.max_v);  // it does reach cruising speed
  expect_limits(r, p, 1.0 / 25);
}

TEST(MotionController, SharpCornerIsNotCut) {
  ControllerParams p;
  MotionController c(p);
  const std::vector<Pose2D> path{{0, 0, 0}, {1.0, 0, 0}, {1.0, 1.0, 0}};
  const RunResult r = run(c, path, {});
  ASSERT_TRUE(r.reached);
  EXPECT_LE(distance(r.final_pose, path.back()), p.goal_tolerance_m);
  // The corner is held: the robot passes within corner_pass of it and never strays far from the path.
  double closest = 1e9;
  for (const Pose2D& q : r.trace) closest = std::min(closest, distance(q, path[1]));
  EXPECT_LE(closest, p.corner_pass_m + 0.005);
  EXPECT_LT(r.max_cross_track, 0.03);
  expect_limits(r, p, 1.0 / 25);
}

TEST(MotionController, GentleBendsAreDrivenWithoutTurningInPlace) {
  ControllerParams p;
  MotionController c(p);
  // A polyline with 20-degree bends, like a pruned A* path along a curve.
  std::vector<Pose2D> path{{0, 0, 0}};
  double th = 0;
  for (int i = 0; i < 6; ++i) {
    path.push_back({path.back().x + 0.5 * std::cos(th), path.back().y + 0.5 * std::sin(th), 0});
    th += deg2rad(20);
  }
  const RunResult r = run(c, path, {});
  ASSERT_TRUE(r.reached);
  EXPECT_EQ(r.stops_before_goal, 0);
  EXPECT_LE(distance(r.final_pose, path.back()), p.goal_tolerance_m);
  EXPECT_LT(r.max_cross_track, 0.05);
  expect_limits(r, p, 1.0 / 25);
}

TEST(MotionController, TurnsInPlaceWhenTheGoalIsBehind) {
  ControllerParams p;
  MotionController c(p);
  const std::vector<Pose2D> path{{0, 0, 0}, {-1.0, 0, 0}};
  const RunResult r = run(c, path, {});
  ASSERT_TRUE(r.reached);
  EXPECT_GT(r.stops_before_goal, 0);  // it turned in place first
  EXPECT_LE(distance(r.final_pose, path.back()), p.goal_tolerance_m);
  EXPECT_LT(r.max_cross_track, 0.02);
}

TEST(MotionController, AlignsToTheFinalHeadingWhenAsked) {
  ControllerParams p;
  p.final_heading_tolerance_rad = 0.05;
  MotionController c(p);
  const std::vector<Pose2D> path{{0, 0, 0}, {1.0, 0.0, kPi / 2}};
  const RunResult r = run(c, path, {});
  ASSERT_TRUE(r.reached);
  EXPECT_LE(distance(r.final_pose, path.back()), p.goal_tolerance_m);
  EXPECT_LE(std::fabs(angle_diff(r.final_pose.theta, kPi / 2)), 0.05 + 0.01);
}

TEST(MotionController, ReachesGoalsWithDelayedPoses) {
  // Poses arrive 0.3 s late (stamped with the time they hold for); prediction along the commands sent
  // keeps the stop within the tolerance.
  ControllerParams p;
  MotionController c(p);
  RunConfig cfg;
  cfg.latency_s = 0.3;
  const std::vector<Pose2D> path{{0, 0, 0}, {1.5, 0, 0}, {1.5, 1.0, 0}, {0.5, 1.5, 0}};
  const RunResult r = run(c, path, cfg);
  ASSERT_TRUE(r.reached);
  EXPECT_LE(distance(r.final_pose, path.back()), p.goal_tolerance_m + 0.005);
  EXPECT_LT(r.max_cross_track, 0.05);
  expect_limits(r, p, 1.0 / 25);
}

TEST(MotionController, SeededRandomPathsAreAllReached) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> len(0.2, 1.5), turn(-2.0, 2.0);
  ControllerParams p;
  for (int k = 0; k < 20; ++k) {
    MotionController c(p);
    std::vector<Pose2D> path{{0, 0, 0}};
    double th = turn(rng);
    const int n = 1 + k % 4;
    for (int i = 0; i < n; ++i) {
      const double l = len(rng);
      path.push_back({path.back().x + l * std::cos(th), path.back().y + l * std::sin(th), 0});
      th += turn(rng);
    }
    const RunResult r = run(c, path, {});
    ASSERT_TRUE(r.reached) << "path " << k;
    EXPECT_LE(distance(r.final_pose, path.back()), p.goal_tolerance_m) << "path " << k;
    EXPECT_LT(r.max_cross_track, 0.06) << "path " << k;
    expect_limits(r, p, 1.0 / 25);
  }
}

TEST(MotionController, StopsWithoutPath) {
  MotionController c;
  c.set_pose({0, {0, 0, 0}});
  const ControllerOutput o = c.step(10000);
  EXPECT_EQ(o.mode, ControllerMode::kIdle);
  EXPECT_EQ(o.v, 0.0);
  EXPECT_EQ(o.w, 0.0);
}

// Gives `c` a 5 m straight path and drives it for 2 s at 25 Hz with fresh poses (t and pose advance);
// returns the last commanded speed.
double drive_up_to_speed(MotionController* c, int64_t* t, Pose2D* pose) {
  c->set_path({{0, 0, 0}, {5, 0, 0}});
  double v = 0;
  for (int i = 0; i < 50; ++i, *t += 40000) {
    c->set_pose({*t, *pose});
    v = c->step(*t).v;
    *pose = unicycle_step(*pose, v, 0, 0.04);
  }
  return v;
}

TEST(MotionController, EmptyPathStopsAMovingRobot) {
  ControllerParams p;
  MotionController c(p);
  int64_t t = 0;
  Pose2D pose;
  double v = drive_up_to_speed(&c, &t, &pose);
  ASSERT_GT(v, 0.3);
  c.clear_path();
  for (int i = 0; i < 20; ++i, t += 40000) {
    c.set_pose({t, pose});
    const ControllerOutput o = c.step(t);
    EXPECT_EQ(o.mode, ControllerMode::kIdle);
    EXPECT_LE(o.v, v);  // braking, never speeding up
    v = o.v;
  }
  EXPECT_EQ(v, 0.0);
}

TEST(MotionController, StopsOnStalePoseByItsOwnTimestamp) {
  ControllerParams p;
  p.pose_timeout_s = 0.5;
  MotionController c(p);
  int64_t t = 0;
  Pose2D pose;
  double v = drive_up_to_speed(&c, &t, &pose);
  ASSERT_GT(v, 0.3);
  // The last pose is kept being re-sent (a stuck link): its utime does not advance, so it ages. It is used
  // while younger than the timeout, then the robot brakes to a stop.
  const int64_t last = t - 40000;
  int driving = 0, stale = 0;
  for (int i = 0; i < 30; ++i, t += 40000) {
    c.set_pose({last, pose});
    const ControllerOutput o = c.step(t);
    if ((t - last) * 1e-6 > p.pose_timeout_s) {
      EXPECT_EQ(o.mode, ControllerMode::kStalePose);
      ++stale;
    } else {
      EXPECT_EQ(o.mode, ControllerMode::kDriving);
      ++driving;
    }
    v = o.v;
  }
  EXPECT_GT(driving, 5);
  EXPECT_GT(stale, 10);
  // A fresh pose resumes driving.
  c.set_pose({t, pose});
  EXPECT_EQ(c.step(t).mode, ControllerMode::kDriving);
}

TEST(MotionController, OlderPoseArrivingLateIsIgnored) {
  MotionController c;
  c.set_path({{0, 0, 0}, {1, 0, 0}});
  c.set_pose({1000000, {0.5, 0, 0}});
  c.set_pose({900000, {0.0, 0, 0}});
  const ControllerOutput o = c.step(1000000);
  EXPECT_NEAR(o.pose_used.x, 0.5, 1e-9);
}

TEST(MotionController, SinglePoseIsAGoal) {
  ControllerParams p;
  MotionController c(p);
  const RunResult r = run(c, {{0.8, 0.3, 0}}, {});
  ASSERT_TRUE(r.reached);
  EXPECT_LE(distance(r.final_pose, {0.8, 0.3, 0}), p.goal_tolerance_m);
}

TEST(MotionController, UnicycleStepIsExactOnArcs) {
  // A full circle of radius 1 returns to the start.
  Pose2D p;
  for (int i = 0; i < 100; ++i) p = unicycle_step(p, 2 * kPi / 100, 2 * kPi / 100, 1.0);
  EXPECT_NEAR(p.x, 0.0, 1e-9);
  EXPECT_NEAR(p.y, 0.0, 1e-9);
  const Pose2D q = unicycle_step({}, 1.0, kPi / 2, 1.0);  // a quarter circle of radius 2/pi
  EXPECT_NEAR(q.x, 2 / kPi, 1e-9);
  EXPECT_NEAR(q.y, 2 / kPi, 1e-9);
  EXPECT_NEAR(q.theta, kPi / 2, 1e-12);
}

}  // namespace
}  // namespace botlab

namespace botlab {
namespace {

TEST(MotionController, PoseTimeOffsetShiftsWhenAPoseHolds) {
  ControllerParams p;
  p.pose_time_offset_s = 0.2;
  p.pose_timeout_s = 0.5;
  MotionController c(p);
  c.set_path({{0, 0, 0}, {1, 0, 0}});
  // Stamped 0.6 s ago but holding for 0.4 s ago: still fresh.
  c.set_pose({400000, {0, 0, 0}});
  EXPECT_EQ(c.step(1000000).mode, ControllerMode::kDriving);
  EXPECT_EQ(c.step(1200000).mode, ControllerMode::kStalePose);
}

}  // namespace
}  // namespace botlab

namespace botlab {
namespace {

TEST(MotionController, TheSamePathSentAgainKeepsItsProgress) {
  ControllerParams p;
  MotionController c(p);
  const std::vector<Pose2D> path{{0, 0, 0}, {0.5, 0, 0}, {0.5, 1.0, 0}};
  c.set_path(path);
  Pose2D pose;
  double v = 0, w = 0;
  int64_t t = 0;
  // Drive past the corner, re-sending the path at every step (as a republishing planner would).
  for (; t < 20'000'000 && pose.y < 0.5; t += 40000) {
    c.set_path(path);
    c.set_pose({t, pose});
    const ControllerOutput o = c.step(t);
    v = o.v;
    w = o.w;
    for (int k = 0; k < 40; ++k) pose = unicycle_step(pose, v, w, 1e-3);
  }
  ASSERT_GE(pose.y, 0.5);
  c.set_path(path);
  c.set_pose({t, pose});
  const ControllerOutput o = c.step(t);
  EXPECT_EQ(o.mode, ControllerMode::kDriving);  // not turning back toward the corner
  EXPECT_GT(o.carrot.y, pose.y);
}

}  // namespace
}  // namespace botlab

namespace botlab {
namespace {

// Pushing against a wall: the commands say "forward" but the measured pose stays put. The controller
// must notice within blocked_time_s (+ the speed-up), back off straight, and then face the path again.
TEST(MotionController, BacksOffWhenThePoseDoesNotFollowTheCommands) {
  ControllerParams p;
  MotionController c(p);
  c.set_path({{0, 0, 0}, {2.0, 0, 0}});
  const int64_t t0 = 1'000'000'000, dt = 20'000;
  Pose2D pose{0, 0, 0};
  bool backed = false;
  double min_v = 1.0;
  int64_t t = t0;
  // The robot is blocked: the pose never moves while the controller commands forward motion.
  for (; t < t0 + 4'000'000 && !backed; t += dt) {
    c.set_pose({t, pose});
    const ControllerOutput out = c.step(t);
    if (out.mode == ControllerMode::kBackingOff) backed = true;
  }
  ASSERT_TRUE(backed) << "no back-off after 4 s of blocked driving";
  EXPECT_LT((t - t0) * 1e-6, p.blocked_time_s + 1.5);
  EXPECT_EQ(c.backoffs(), 1);
  // Backing off: the robot now moves with the (negative) commands until it is backoff_distance_m back.
  int backing_steps = 0;
  for (int k = 0; k < 400; ++k, t += dt) {
    c.set_pose({t, pose});
    const ControllerOutput out = c.step(t);
    min_v = std::min(min_v, out.v);
    pose = unicycle_step(pose, out.v, out.w, dt * 1e-6);
    if (out.mode != ControllerMode::kBackingOff) break;
    ++backing_steps;
  }
  EXPECT_GT(backing_steps, 0);
  EXPECT_LT(min_v, 0.0);
  EXPECT_GE(min_v, -p.backoff_speed - 1e-9);
  EXPECT_NEAR(pose.x, -p.backoff_distance_m, 0.03);  // backed straight, about the distance asked
  EXPECT_NEAR(pose.y, 0.0, 1e-6);
  // Then it drives the path again, forward.
  double max_v = 0.0;
  for (int k = 0; k < 200; ++k, t += dt) {
    c.set_pose({t, pose});
    const ControllerOutput out = c.step(t);
    EXPECT_NE(out.mode, ControllerMode::kBackingOff);
    max_v = std::max(max_v, out.v);
    pose = unicycle_step(pose, out.v, out.w, dt * 1e-6);
  }
  EXPECT_GT(max_v, 0.1);
  EXPECT_GT(pose.x, 0.2);
}

// A robot that moves as commanded is never taken for blocked, even creeping into the goal.
TEST(MotionController, DoesNotBackOffWhileMoving) {
  MotionController c;
  c.set_path({{0, 0, 0}, {1.0, 0, 0}, {1.0, 1.0, 0}});
  const int64_t t0 = 1'000'000'000, dt = 20'000;
  Pose2D pose{0, 0, 0};
  for (int64_t t = t0; t < t0 + 15'000'000; t += dt) {
    c.set_pose({t, pose});
    const ControllerOutput out = c.step(t);
    ASSERT_NE(out.mode, ControllerMode::kBackingOff) << "at t " << (t - t0) * 1e-6 << " s";
    pose = unicycle_step(pose, out.v, out.w, dt * 1e-6);
  }
  EXPECT_TRUE(c.reached());
  EXPECT_EQ(c.backoffs(), 0);
}

}  // namespace
}  // namespace botlab
