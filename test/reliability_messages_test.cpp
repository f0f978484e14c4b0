// Messages that real robots send wrong, each replayed through SlamSystem
// (slam_main's core, fed as slam_main feeds it: slam/slam_lcm.hpp) on a shipped simulator log that the test tampers with:
//  - odometry that jumps by metres: from the middle of the log the ODOMETRY is shifted by about 5 m and
//    turned (a driver restart that re-zeroes it, a reset by another process). The jump is not motion:
//    it is taken as an odometry reset (counted, one warning), the particles are not teleported, and
//    localization and full SLAM stay within the localization targets (mean <= 3 cm, max <= 10 cm) after
//    it. With the check off the same log loses the robot, which shows what the check guards against;
//  - time going backwards: a stale ODOMETRY message and a LIDAR scan re-sent from 2 s earlier are
//    ignored and counted, not fed to the filter as motion back in time;
//  - poses outside the map: the map is clipped, not grown (its size stays, the beams are counted, one
//    warning says so).
#include <gtest/gtest.h>

#include <deque>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/lcm_log.hpp"
#include "slam/map_file.hpp"
#include "slam/slam_lcm.hpp"
#include "slam/slam_system.hpp"
#include "slam/trajectory_metrics.hpp"

using namespace botlab;
namespace fs = std::filesystem;

namespace {

std::string data(const std::string& name) { return std::string(BOTLAB_DATA_DIR) + "/" + name; }
const char* kLog = "obstacle_10mx10m_5cm.log";
const char* kMap = "obstacle_10mx10m_5cm.map";

bool have_log() { return fs::exists(data(kLog)) && fs::exists(data(kMap)); }

// What a test may do to the stream: each hook gets the message and feeds the system what it wants.
struct Tamper {
  std::function<void(SlamSystem&, const odometry_t&, int64_t)> odometry;  // default: feed as is
  std::function<void(SlamSystem&, const lidar_t&, int64_t)> lidar;
  std::function<void(SlamSystem&, const pose_xyt_t&, int64_t)> true_pose;  // default: only recorded as truth
};

struct Replay {
  SlamStats stats;
  std::vector<std::string> warnings;
  std::vector<TimedPose> trajectory;
  std::vector<PoseError> errors;  // per scan, against TRUE_POSE (the logs start at (0, 0, 0) in both frames)
  GridGeometry map_geometry;
  int64_t known_cells = 0;
};

// The log's first and last event times.
std::pair<int64_t, int64_t> log_span(const std::string& log) {
  LogReader r(log);
  r.set_warning_sink([](const std::string&) {});
  const LogReadStats& s = r.run();
  return {s.first_utime, s.last_utime};
}

Replay replay(const std::string& log, const SlamParams& p, const Tamper& tamper) {
  Replay r;
  SlamOutputs out;
  out.warning = [&](const std::string& w) { r.warnings.push_back(w); };
  SlamSystem system(p, out);
  std::vector<TimedPose> truth;
  LogReader reader(log);
  reader.set_warning_sink([](const std::string&) {});
  reader.on<lidar_t>("LIDAR", [&](const lidar_t& m, int64_t t) {
    if (tamper.lidar) tamper.lidar(system, m, t); else feed_lidar(system, m, t);
  });
  reader.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t& m, int64_t t) {
    truth.push_back(timed_pose_from_msg(m));
    if (tamper.true_pose) tamper.true_pose(system, m, t);
  });
  reader.on<odometry_t>("ODOMETRY", [&](const odometry_t& m, int64_t t) {
    if (tamper.odometry) tamper.odometry(system, m, t); else feed_odometry(system, m, t);
  });
  reader.run();
  system.finish(reader.stats().last_utime);
  r.stats = system.stats();
  r.trajectory = system.trajectory();
  TrajectoryErrorParams ep;
  ep.align_start = false;
  r.errors = trajectory_errors(r.trajectory, truth, ep).per_pose;
  r.map_geometry = system.map().geometry();
  for (int y = 0; y < r.map_geometry.height; ++y)
    for (int x = 0; x < r.map_geometry.width; ++x) r.known_cells += system.map()(x, y) != 0;
  return r;
}

// Error statistics of the estimates at or after `from`.
ErrorStats errors_from(const Replay& r, int64_t from) {
  std::vector<PoseError> v;
  for (const PoseError& e : r.errors)
    if (e.utime >= from) v.push_back(e);
  return error_stats(v);
}

bool warned(const Replay& r, const std::string& text) {
  for (const std::string& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

void print(const char* what, const ErrorStats& e) {
  std::printf("%s: %lld scans, mean %.2f cm, max %.2f cm, heading %.2f deg\n", what, static_cast<long long>(e.count),
              100 * e.mean_m, 100 * e.max_m, rad2deg(e.mean_heading_rad));
}

SlamParams localization() {
  SlamParams p;
  p.mode = SlamMode::kLocalizationOnly;
  p.localization_map = load_map(data(kMap));
  p.pf.seed = 7;
  return p;
}

SlamParams full_slam() {
  SlamParams p;
  p.mode = SlamMode::kFullSlam;
  p.pf.seed = 3;
  p.pf.num_particles = 300;  // slam_main's full SLAM default
  return p;
}

// From `jump_utime` on, the odometry is reported in a frame shifted by 5 m and turned by 1.2 rad.
Tamper odometry_jump_at(int64_t jump_utime) {
  Tamper t;
  t.odometry = [jump_utime](SlamSystem& s, const odometry_t& m, int64_t ev) {
    odometry_t o = m;
    if (o.utime >= jump_utime) {
      const Pose2D moved = compose(Pose2D{-4.0, 3.0, 1.2}, Pose2D{m.x, m.y, m.theta});
      o.x = static_cast<float>(moved.x);
      o.y = static_cast<float>(moved.y);
      o.theta = static_cast<float>(moved.theta);
    }
    feed_odometry(s, o, ev);
  };
  return t;
}

void expect_within_targets_after(const Replay& r, int64_t from, const char* what) {
  const ErrorStats before = errors_from(r, 0), after = errors_from(r, from);
  print((std::string(what) + ", whole log").c_str(), before);
  print((std::string(what) + ", after the fault").c_str(), after);
  ASSERT_GT(after.count, 100) << what;
  EXPECT_LE(after.mean_m, 0.03) << what;
  EXPECT_LE(after.max_m, 0.10) << what;
  EXPECT_LE(rad2deg(after.mean_heading_rad), 1.5) << what;
}

}  // namespace

TEST(OdometryJump, LocalizationKeepsTrackingThroughAJumpOfMetres) {
  if (!have_log()) GTEST_SKIP() << "no shipped obstacle log in data/";
  const auto [first, last] = log_span(data(kLog));
  const int64_t jump = first + (last - first) / 2;
  const Replay r = replay(data(kLog), localization(), odometry_jump_at(jump));
  EXPECT_EQ(r.stats.odometry_jumps, 1);
  EXPECT_TRUE(warned(r, "odometry reset"));
  EXPECT_EQ(r.stats.scans_lost, 0);
  expect_within_targets_after(r, jump, "localization");
}

TEST(OdometryJump, FullSlamKeepsTrackingThroughAJumpOfMetres) {
  if (!have_log()) GTEST_SKIP() << "no shipped obstacle log in data/";
  const auto [first, last] = log_span(data(kLog));
  const int64_t jump = first + (last - first) / 2;
  const Replay r = replay(data(kLog), full_slam(), odometry_jump_at(jump));
  EXPECT_EQ(r.stats.odometry_jumps, 1);
  EXPECT_TRUE(warned(r, "odometry reset"));
  expect_within_targets_after(r, jump, "full SLAM");
}

// Without the check the jump is fed to the action model as motion: every particle moves by metres and
// the filter (no injection by default) loses the robot. This is what the two tests above guard against.
TEST(OdometryJump, WithoutTheCheckTheJumpTeleportsTheParticles) {
  if (!have_log()) GTEST_SKIP() << "no shipped obstacle log in data/";
  const auto [first, last] = log_span(data(kLog));
  const int64_t jump = first + (last - first) / 2;
  SlamParams p = localization();
  p.odometry_continuity.enabled = false;
  p.pf.num_particles = 300;  // lost either way: fewer particles keep the test short
  const Replay r = replay(data(kLog), p, odometry_jump_at(jump));
  print("localization, check off, after the jump", errors_from(r, jump));
  EXPECT_EQ(r.stats.odometry_jumps, 0);
  EXPECT_GT(errors_from(r, jump).max_m, 1.0);
}

// The unmodified logs have no step the check takes for a jump (no false alarms on real motion): the
// shipped simulator logs, and the real Mbot logs when ../shared is there.
TEST(OdometryJump, NoJumpIsReportedOnUnmodifiedLogs) {
  int found = 0;
  const std::string shared = std::string(BOTLAB_SHARED_DIR) + "/botlab/logs/";
  for (const std::string& log :
       {data("obstacle_10mx10m_5cm.log"), data("drive_square_10mx10m_5cm.log"), data("convex_10mx10m_5cm.log"),
        shared + "sweep_drive_square_10mx10m_5cm.log", shared + "mapping_convex_10mx10m_5cm_offcenter.log"}) {
    if (!fs::exists(log)) continue;
    ++found;
    SlamParams p = full_slam();
    p.pf.num_particles = 20;  // only the odometry check matters here
    SlamSystem system(p, {});
    LogReader reader(log);
    reader.set_warning_sink([](const std::string&) {});
    reader.on<odometry_t>("ODOMETRY", [&](const odometry_t& m, int64_t t) { feed_odometry(system, m, t); });
    reader.run();
    EXPECT_GT(system.stats().odometry_received, 100) << log;
    EXPECT_EQ(system.stats().odometry_jumps, 0) << log;
    std::printf("%s: %lld odometry messages, %lld not after their predecessor (ignored)\n", log.c_str(),
                static_cast<long long>(system.stats().odometry_received),
                static_cast<long long>(system.stats().odometry_out_of_order));
  }
  if (found == 0) GTEST_SKIP() << "no logs found";
}

// Time going backwards: at a third of the log a stale ODOMETRY message (stamped 1 s in the past), and at
// two thirds the scan of 2 s earlier re-sent (a replayed or restarted source). Both are ignored and
// counted; the trajectory only moves forward in time and stays within the targets.
TEST(TimeGoingBackwards, StaleOdometryAndAReplayedScanAreIgnoredAndCounted) {
  if (!have_log()) GTEST_SKIP() << "no shipped obstacle log in data/";
  const auto [first, last] = log_span(data(kLog));
  const int64_t stale_at = first + (last - first) / 3, replay_at = first + 2 * (last - first) / 3;
  bool stale_sent = false, replay_sent = false;
  std::deque<lidar_t> recent;
  Tamper t;
  t.odometry = [&](SlamSystem& s, const odometry_t& m, int64_t ev) {
    feed_odometry(s, m, ev);
    if (!stale_sent && m.utime >= stale_at) {
      odometry_t old = m;
      old.utime -= 1'000'000;
      old.x += 0.5f;  // were it used, a visible error
      feed_odometry(s, old, ev);
      stale_sent = true;
    }
  };
  t.lidar = [&](SlamSystem& s, const lidar_t& m, int64_t ev) {
    feed_lidar(s, m, ev);
    recent.push_back(m);
    while (recent.size() > 11) recent.pop_front();  // 5 Hz: the front is 2 s old
    if (!replay_sent && m.utime >= replay_at && recent.size() == 11) {
      feed_lidar(s, recent.front(), ev);
      replay_sent = true;
    }
  };
  const Replay r = replay(data(kLog), localization(), t);
  ASSERT_TRUE(stale_sent && replay_sent);
  EXPECT_EQ(r.stats.odometry_out_of_order, 1);
  EXPECT_EQ(r.stats.scans_out_of_order, 1);
  EXPECT_TRUE(warned(r, "time went backwards"));
  for (std::size_t i = 1; i < r.trajectory.size(); ++i)
    ASSERT_GT(r.trajectory[i].utime, r.trajectory[i - 1].utime) << "pose " << i;
  expect_within_targets_after(r, 0, "localization with time going backwards");
}

// Poses outside a fixed map (SlamParams::map_grows off, as --map-width etc. ask): mapping-only with the
// true poses on a 3 m x 3 m map, from which the robot drives out. The map is clipped, not grown: its
// geometry stays, the beams that start or end outside are counted and one warning says the map is
// clipped; what lies inside is still mapped.
TEST(PosesOutsideTheMap, TheMapIsClippedNotGrownAndSaysSo) {
  if (!have_log()) GTEST_SKIP() << "no shipped obstacle log in data/";
  SlamParams p;
  p.mode = SlamMode::kMappingOnly;
  p.map_grows = false;
  p.map_geometry = GridGeometry{-1.5, -1.5, 0.05, 60, 60};
  Tamper t;
  t.true_pose = [](SlamSystem& s, const pose_xyt_t& m, int64_t ev) { feed_pose(s, m, ev); };
  const Replay r = replay(data(kLog), p, t);
  EXPECT_EQ(r.map_geometry.width, 60);
  EXPECT_EQ(r.map_geometry.height, 60);
  EXPECT_DOUBLE_EQ(r.map_geometry.origin_x, -1.5);
  EXPECT_DOUBLE_EQ(r.map_geometry.origin_y, -1.5);
  EXPECT_GT(r.stats.hits_outside_map, 1000);
  EXPECT_GT(r.stats.beams_from_outside, 0) << "the robot should have left the 3 m x 3 m map";
  EXPECT_TRUE(warned(r, "clipped (not grown)"));
  EXPECT_GT(r.stats.scans_processed, 300);
  EXPECT_GT(r.known_cells, 60 * 60 / 4);  // the part of the arena inside the map is mapped
  std::printf("clipped: %lld hits outside, %lld beams from outside, %lld of %d cells known\n",
              static_cast<long long>(r.stats.hits_outside_map), static_cast<long long>(r.stats.beams_from_outside),
              static_cast<long long>(r.known_cells), 60 * 60);
}
