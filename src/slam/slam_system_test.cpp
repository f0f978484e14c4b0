#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "slam/slam_offline.hpp"
#include "slam/slam_system.hpp"

using namespace botlab;

namespace {
// A scan of n beams all at range r, times spanning [t, t + span].
ScanMessage scan_msg(int64_t t, int64_t span, int n = 8, float r = 1.0f) {
  ScanMessage m;
  m.utime = t;
  m.num_ranges = n;
  for (int i = 0; i < n; ++i) {
    m.ranges.push_back(r);
    m.thetas.push_back(static_cast<float>(2 * kPi * i / n));
    m.times.push_back(t + span * i / (n - 1));
    m.intensities.push_back(0);
  }
  return m;
}
TimedPose pose_msg(int64_t t, double x = 0, double y = 0, double th = 0) { return {t, {x, y, th}}; }
// A published map: its scan utime and width.
struct PublishedMap {
  int64_t utime;
  int width;
};
struct Recorder {
  std::vector<std::pair<TimedPose, int64_t>> poses;
  std::vector<std::pair<PublishedMap, int64_t>> maps;
  std::vector<std::string> warnings;
  SlamOutputs outputs() {
    SlamOutputs o;
    o.pose = [this](const TimedPose& p, int64_t t) { poses.push_back({p, t}); };
    o.map = [this](const OccupancyGrid& m, int64_t utime, int64_t t) { maps.push_back({{utime, m.width()}, t}); };
    o.warning = [this](const std::string& w) { warnings.push_back(w); };
    return o;
  }
};
}  // namespace

TEST(SlamSystem, AScanWaitsForThePoseAtItsEnd) {
  Recorder rec;
  SlamSystem s(SlamParams{}, rec.outputs());
  s.on_pose(pose_msg(1000000), 10);
  s.on_scan(scan_msg(1000000, 200000), 11);
  EXPECT_EQ(s.stats().scans_processed, 0);  // the end pose (t = 1.2 s) is not known yet
  s.on_pose(pose_msg(1100000), 12);
  EXPECT_EQ(s.stats().scans_processed, 0);
  s.on_pose(pose_msg(1200000, 0.1f), 13);
  ASSERT_EQ(s.stats().scans_processed, 1);
  ASSERT_EQ(rec.poses.size(), 1u);
  EXPECT_EQ(rec.poses[0].first.utime, 1000000);  // SLAM_POSE carries the scan's utime
  EXPECT_FLOAT_EQ(rec.poses[0].first.pose.x, 0.1f);   // and the pose at the scan's end
  EXPECT_EQ(rec.poses[0].second, 13);            // emitted at the triggering input's event time
  ASSERT_EQ(rec.maps.size(), 1u);
  EXPECT_EQ(rec.maps[0].first.utime, 1000000);
  EXPECT_EQ(rec.maps[0].first.width, 200);
  // The first beam (theta 0, +x) leaves from the start pose (0, 0): it ends 1 m out, in cell 120.
  EXPECT_EQ(s.map()(120, 100), 3);
  EXPECT_EQ(s.map()(122, 100), 0);
}

// Localization and full SLAM place a scan by odometry: the odometry message that passes the scan's end
// releases its pose at once (live, the pose does not wait for the next scan).
TEST(SlamSystem, TheOdometryPastAScansEndReleasesItsPose) {
  for (const SlamMode mode : {SlamMode::kFullSlam, SlamMode::kLocalizationOnly}) {
    SlamParams p;
    p.mode = mode;
    p.pf.num_particles = 20;
    if (mode == SlamMode::kLocalizationOnly) {
      p.localization_map = OccupancyGrid::centered(4.0, 4.0, 0.05);
      p.localization_map(70, 40) = 100;  // one wall cell to localize against
    }
    Recorder rec;
    SlamSystem s(p, rec.outputs());
    auto odom = [&](int64_t t, int64_t event) {
      TimedPose o{};
      o.utime = t;
      s.on_odometry(o, event);
    };
    odom(1000000, 10);
    s.on_scan(scan_msg(1000000, 200000), 11);
    odom(1100000, 12);
    EXPECT_TRUE(rec.poses.empty()) << "the scan's end (t = 1.2 s) is not covered yet";
    odom(1200000, 13);
    ASSERT_EQ(rec.poses.size(), 1u) << slam_mode_name(mode);
    EXPECT_EQ(rec.poses[0].first.utime, 1000000);
    EXPECT_EQ(rec.poses[0].second, 13);  // on the odometry message, before any later scan
  }
}

TEST(SlamSystem, MapEveryNScansAndAFinalMap) {
  Recorder rec;
  SlamParams p;
  p.map_every_n_scans = 3;
  SlamSystem s(p, rec.outputs());
  for (int k = 0; k < 7; ++k) {
    s.on_pose(pose_msg(k * 200000), k);
    s.on_scan(scan_msg(k * 200000, 190000), k);
  }
  s.on_pose(pose_msg(7 * 200000), 99);
  EXPECT_EQ(s.stats().scans_processed, 7);
  EXPECT_EQ(rec.maps.size(), 2u);  // after scans 3 and 6
  s.finish(100);
  EXPECT_EQ(rec.maps.size(), 3u);  // the final map (scan 7)
  EXPECT_EQ(rec.maps.back().first.utime, 6 * 200000);
  s.finish(101);
  EXPECT_EQ(rec.maps.size(), 3u);  // nothing new
}

TEST(SlamSystem, FinishFlushesScansWithinTheToleranceAndDropsOthers) {
  Recorder rec;
  SlamSystem s(SlamParams{}, rec.outputs());
  s.on_pose(pose_msg(0), 0);
  s.on_scan(scan_msg(0, 200000), 1);           // end 0.2 s past the last pose: within 0.25 s
  s.on_scan(scan_msg(5000000, 200000), 2);     // 5 s later: no pose near it
  s.finish(3);
  EXPECT_EQ(s.stats().scans_processed, 1);
  EXPECT_EQ(s.stats().scans_without_pose, 1);
  EXPECT_EQ(rec.warnings.size(), 1u);
}

TEST(SlamSystem, PosesOnAnotherClockAreReportedOnce) {
  Recorder rec;
  SlamSystem s(SlamParams{}, rec.outputs());
  for (int k = 0; k < 5; ++k) {
    s.on_pose(pose_msg(900000000000 + k * 200000), k);
    s.on_scan(scan_msg(k * 200000, 190000), k);
  }
  EXPECT_EQ(s.stats().scans_processed, 0);
  EXPECT_EQ(s.stats().scans_without_pose, 5);
  EXPECT_EQ(rec.warnings.size(), 1u);
}

TEST(SlamSystem, BadScansAndOutOfOrderPosesAreCounted) {
  Recorder rec;
  SlamSystem s(SlamParams{}, rec.outputs());
  ScanMessage bad = scan_msg(0, 1000);
  bad.num_ranges = 3;  // does not match the arrays
  s.on_scan(bad, 0);
  EXPECT_EQ(s.stats().scans_rejected, 1);
  s.on_pose(pose_msg(10), 0);
  s.on_pose(pose_msg(5), 0);
  EXPECT_EQ(s.stats().poses_out_of_order, 1);
}

TEST(SlamSystem, ScansStampedAtOnceAreSpreadOverTheMeasuredPeriod) {
  Recorder rec;
  SlamSystem s(SlamParams{}, rec.outputs());
  s.on_scan(scan_msg(0, 100), 0);        // first scan: the default period
  EXPECT_DOUBLE_EQ(s.stats().last_scan_period_s, 0.2);
  s.on_scan(scan_msg(75000, 100), 0);    // 13 Hz robot
  EXPECT_DOUBLE_EQ(s.stats().last_scan_period_s, 0.075);
  s.on_scan(scan_msg(2000000, 100), 0);  // a gap: back to the default
  EXPECT_DOUBLE_EQ(s.stats().last_scan_period_s, 0.2);
}

TEST(SlamSystem, AbsurdScanStampsDoNotOverflowThePeriod) {
  // Stamps 1e19 us apart: their int64 difference would overflow (undefined; the sanitizer build
  // traps it); the gap is just not a scan period, and the next normal step is measured again.
  Recorder rec;
  SlamSystem s(SlamParams{}, rec.outputs());
  s.on_scan(scan_msg(-5000000000000000000LL, 100), 0);
  s.on_scan(scan_msg(5000000000000000000LL, 100), 0);
  s.on_scan(scan_msg(-5000000000000000000LL, 100), 0);  // and backwards
  EXPECT_EQ(s.stats().scans_received, 3);
  s.on_scan(scan_msg(1000000, 100), 0);  // from an absurd stamp: a gap, the default period
  EXPECT_DOUBLE_EQ(s.stats().last_scan_period_s, 0.2);
  s.on_scan(scan_msg(1075000, 100), 0);
  EXPECT_DOUBLE_EQ(s.stats().last_scan_period_s, 0.075);
}

TEST(SlamSystem, BadModeParametersAreRejected) {
  SlamParams p;
  p.mode = SlamMode::kLocalizationOnly;  // without a map
  EXPECT_THROW(SlamSystem(p, {}), std::invalid_argument);
  p.localization_map = OccupancyGrid(GridGeometry{0, 0, 0.05, 20, 20});  // a map without obstacles
  EXPECT_THROW(SlamSystem(p, {}), std::invalid_argument);
  p.mode = SlamMode::kFullSlam;
  EXPECT_NO_THROW(SlamSystem(p, {}));
  p.pf.num_particles = 0;
  EXPECT_THROW(SlamSystem(p, {}), std::invalid_argument);
  p.pf.num_particles = 100;
  p.mode = SlamMode::kMappingOnly;
  p.map_geometry.width = 0;
  EXPECT_NO_THROW(SlamSystem(p, {}));  // a growing map takes only the cell size from map_geometry
  p.map_block_m = 0.01;                 // a block smaller than a cell
  EXPECT_THROW(SlamSystem(p, {}), std::invalid_argument);
  p.map_block_m = 5.0;
  p.map_grows = false;                  // a fixed map needs a size
  EXPECT_THROW(SlamSystem(p, {}), std::invalid_argument);
}

// A turn that speeds up within a scan: the pose stream's heading at each beam's time, not the constant-rate
// line between the scan's start and end poses, must end up in the beam's direction (pose.theta - theta).
TEST(SlamSystem, BeamAnglesFollowTheHeadingOfThePoseStreamWithinAScan) {
  LaserScan scan;
  scan.utime = 1'000'200'000;
  const int n = 11;
  for (int i = 0; i < n; ++i) {
    scan.ranges.push_back(1.0f);
    scan.thetas.push_back(static_cast<float>(0.5 * i));
    scan.times.push_back(1'000'000'000 + i * 20'000);
  }
  // Heading 2 * t^2 (t in s from the scan's start): 0 -> 0.08 rad over 0.2 s, accelerating.
  PoseBuffer poses;
  for (int k = -2; k <= 12; ++k) {
    const double t = k * 0.02;
    ASSERT_TRUE(poses.add({1'000'000'000 + k * 20'000, {0.0, 0.0, 2.0 * t * t * (t > 0 ? 1.0 : -1.0)}}));
  }
  const Pose2D start = *poses.at(scan.start_utime()), end = *poses.at(scan.end_utime());
  LaserScan out;
  SlamSystem::deskew_heading_changes(scan, poses, start, end, &out);
  ASSERT_EQ(out.size(), scan.size());
  for (int i = 0; i < n; ++i) {
    const double t = i * 0.02, alpha = t / 0.2;
    const double line = start.theta + alpha * (end.theta - start.theta), truth = 2.0 * t * t;
    // The beam's world direction with the constant-rate heading and the corrected angle equals the one
    // with the true heading and the original angle.
    EXPECT_NEAR(line - out.thetas[i], truth - scan.thetas[i], 1e-5) << "beam " << i;
    EXPECT_EQ(out.ranges[i], scan.ranges[i]);
    EXPECT_EQ(out.times[i], scan.times[i]);
  }
  // The scan's ends sit on the line: unchanged there.
  EXPECT_NEAR(out.thetas.front(), scan.thetas.front(), 1e-6);
  EXPECT_NEAR(out.thetas.back(), scan.thetas.back(), 1e-6);
}

// Stamps far from a stream's recent ones (common/stream_clock.hpp): an outlier is counted and never the
// reference, so the scans and poses after it are processed as before.
TEST(SlamSystem, StampOutliersAreCountedAndLaterMessagesGoOn) {
  Recorder rec;
  SlamSystem s(SlamParams{}, rec.outputs());
  const int64_t t0 = 1'700'000'000'000'000;
  for (int k = 0; k < 10; ++k) {
    const int64_t t = t0 + k * 200000;
    s.on_pose(pose_msg(t), t);
    if (k == 4) {
      s.on_pose(pose_msg(int64_t{1} << 62, 5.0f), t);
      s.on_scan(scan_msg(int64_t{1} << 62, 190000), t);
      s.on_scan(scan_msg(t0 - 3'600'000'000, 190000), t);
    }
    s.on_scan(scan_msg(t, 190000), t);
  }
  s.on_pose(pose_msg(t0 + 10 * 200000), t0 + 10 * 200000);
  EXPECT_EQ(s.stats().scans_processed, 10);
  EXPECT_EQ(s.stats().scans_stamp_outliers, 2);
  EXPECT_EQ(s.stats().poses_stamp_outliers, 1);
  EXPECT_EQ(s.stats().scans_out_of_order, 0);
  for (const auto& p : rec.poses) EXPECT_LT(p.first.utime, int64_t{1} << 61);
}

TEST(SlamSystem, ARestartedStreamIsFollowed) {
  Recorder rec;
  SlamSystem s(SlamParams{}, rec.outputs());
  const int64_t t0 = 1'700'000'000'000'000;
  int64_t ev = 0;
  for (int pass = 0; pass < 2; ++pass) {  // the same stamps twice: a replayed log
    for (int k = 0; k < 40; ++k, ev += 200000) {  // 8 s: further back than a late message
      s.on_pose(pose_msg(t0 + k * 200000), ev);
      s.on_scan(scan_msg(t0 + k * 200000, 190000), ev);
    }
  }
  EXPECT_EQ(s.stats().stream_restarts, 2);  // the pose stream and the scan stream
  // The first pass, and the second after the confirmation (a few scans).
  EXPECT_GE(s.stats().scans_processed, 39 + 30);
}

// A live adapter that drops scans (it could not keep up) still measures the scan period between the scans
// that arrived, so scans stamped at once keep their true spread.
TEST(SlamSystem, DroppedScansStillMeasureTheScanPeriod) {
  SlamSystem s(SlamParams{}, {});
  const int64_t t0 = 1'700'000'000'000'000;
  for (int k = 0; k < 10; ++k) {
    const int64_t t = t0 + k * 200000;
    s.on_pose(pose_msg(t), t);
    ScanMessage m = scan_msg(t, 0);  // stamped at once
    if (k % 2 == 1) s.on_scan_dropped(m.utime, t); else s.on_scan(m, t);
  }
  EXPECT_EQ(s.stats().scans_dropped_busy, 5);
  EXPECT_NEAR(s.stats().last_scan_period_s, 0.2, 1e-9);
}

// Full SLAM with scans that have no valid beam: the pose follows odometry (never frozen), nothing is mapped.
TEST(SlamSystem, ScansWithoutReturnsFollowOdometry) {
  SlamParams p;
  p.mode = SlamMode::kFullSlam;
  p.pf.num_particles = 50;
  Recorder rec;
  SlamSystem s(p, rec.outputs());
  const int64_t t0 = 1'700'000'000'000'000;
  auto odom = [&](int64_t t, double x) {
    TimedPose o{};
    o.utime = t;
    o.pose.x = static_cast<float>(x);
    s.on_odometry(o, t);
  };
  for (int k = 0; k <= 40; ++k) {
    const int64_t t = t0 + k * 200000;
    const double x = 0.05 * k;  // 0.25 m/s along x
    for (int j = 0; j < 10; ++j) odom(t + j * 20000, x + 0.005 * j);
    const float r = k < 5 ? 1.0f : std::numeric_limits<float>::quiet_NaN();
    s.on_scan(scan_msg(t, 190000, 36, r), t);
  }
  ASSERT_GE(rec.poses.size(), 35u);
  EXPECT_GE(s.stats().scans_without_returns, 30);
  // From the first scan without returns to the last, the pose moves as odometry did (a ring of walls 1 m
  // around the start is all the scans with returns saw, so only the motion is compared).
  const TimedPose* first = nullptr;
  for (const auto& p : rec.poses)
    if (p.first.utime == t0 + 5 * 200000) first = &p.first;
  ASSERT_NE(first, nullptr);
  const TimedPose& last = rec.poses.back().first;
  const double odometry_moved = 0.05 * static_cast<double>(last.utime - first->utime) / 200000;
  EXPECT_GT(odometry_moved, 1.0);
  EXPECT_NEAR(last.pose.x - first->pose.x, odometry_moved, 0.03) << "the pose froze";
  EXPECT_NEAR(last.pose.y - first->pose.y, 0.0, 0.03);
}

namespace {
// A scan from (x, 0, 0) in a 4 m x 4 m square room centred on the origin, n beams over [t, t + span].
ScanMessage room_scan(int64_t t, int64_t span, double x, int n = 90) {
  ScanMessage m = scan_msg(t, span, n);
  for (int i = 0; i < n; ++i) {
    const double a = -m.thetas[i];  // the beam points along pose.theta - theta
    const double dx = std::cos(a), dy = std::sin(a);
    double r = 1e9;
    if (dx > 1e-9) r = std::min(r, (2.0 - x) / dx);
    if (dx < -1e-9) r = std::min(r, (-2.0 - x) / dx);
    if (dy > 1e-9) r = std::min(r, 2.0 / dy);
    if (dy < -1e-9) r = std::min(r, -2.0 / dy);
    m.ranges[i] = static_cast<float>(r);
  }
  return m;
}
// Drives the room along x at 0.05 m a scan from t0, odometry reading odometry_scale times the motion: ten
// messages a scan period, the step between scans and none during one.
void drive_room(SlamSystem& s, int64_t t0, int scans, double odometry_scale) {
  for (int k = 0; k < scans; ++k) {
    const int64_t t = t0 + k * 200000;
    for (int j = 0; j < 10; ++j) {
      TimedPose m{};
      m.utime = t + j * 20000;
      m.pose.x = static_cast<float>(odometry_scale * 0.05 * k);
      s.on_odometry(m, m.utime);
    }
    s.on_scan(room_scan(t, 190000, 0.05 * k), t);
  }
}
}  // namespace

TEST(SlamSystem, ScanMatchFrontEndPublishesItsEstimatesAndTheOptimisedTrajectory) {
  SlamParams p;
  p.mode = SlamMode::kFullSlam;
  p.front_end = SlamFrontEnd::kScanMatch;
  p.pf.num_particles = 10;
  Recorder rec;
  int particles = 0;
  SlamOutputs o = rec.outputs();
  o.particles = [&](const std::vector<Particle>&, int64_t, int64_t) { ++particles; };
  SlamSystem s(p, o);
  EXPECT_TRUE(s.loop_closure_ran());
  const int64_t t0 = 1'700'000'000'000'000;
  const int scans = 30;
  drive_room(s, t0, scans, 0.8);  // odometry reads 20% short
  s.finish(t0 + scans * 200000);
  EXPECT_EQ(particles, 0);
  ASSERT_GE(rec.poses.size(), static_cast<std::size_t>(scans - 1));
  EXPECT_EQ(rec.poses[3].first.utime, t0 + 3 * 200000);  // SLAM_POSE carries the scan's utime
  const auto& traj = s.trajectory();
  ASSERT_EQ(traj.size(), rec.poses.size());
  EXPECT_EQ(traj[3].utime, t0 + 3 * 200000 + 190000);  // the trajectory is at the scans' end times
  EXPECT_NEAR(traj.back().pose.x, 0.05 * (scans - 1), 0.05);  // as the walls say, not odometry (1.16 m)
  const auto opt = s.optimized_trajectory();
  ASSERT_EQ(opt.size(), traj.size());
  EXPECT_EQ(opt[3].utime, traj[3].utime);
  EXPECT_GT(s.stats().graph_nodes, 3);
  EXPECT_GT(s.stats().scans_mapped, 0);
  ASSERT_FALSE(rec.maps.empty());
  // The east wall (x = 2) is in the published map.
  const OccupancyGrid& map = s.map();
  const CellIndex c = map.geometry().world_to_cell(2.02, 0.0);
  int occupied = 0;
  for (int dx = -2; dx <= 2; ++dx) occupied += map.value_or_unknown(c.x + dx, c.y) > 0;
  EXPECT_GT(occupied, 0);
}

// Odometry that lies (it reads 40% long) is followed by the scans, and the stretches it contradicts are
// counted; the robot on true odometry counts none.
TEST(SlamSystem, OdometryTheScansContradictIsCounted) {
  for (const double scale : {1.0, 1.4}) {
    SlamParams p;
    p.mode = SlamMode::kFullSlam;
    p.front_end = SlamFrontEnd::kScanMatch;
    Recorder rec;
    SlamSystem s(p, rec.outputs());
    const int64_t t0 = 1'700'000'000'000'000;
    drive_room(s, t0, 30, scale);
    s.finish(t0 + 30 * 200000);
    ASSERT_NEAR(s.trajectory().back().pose.x, 0.05 * 29, 0.05) << "scale " << scale;
    if (scale == 1.0) EXPECT_EQ(s.stats().odometry_disagreements, 0);
    else EXPECT_GE(s.stats().odometry_disagreements, 1);
    EXPECT_EQ(s.stats().odometry_frozen_scans, 0);
  }
}

TEST(SlamSystem, AStationaryRobotIsSaidOnce) {
  SlamParams p;
  p.mode = SlamMode::kFullSlam;
  p.pf.num_particles = 10;
  Recorder rec;
  SlamSystem s(p, rec.outputs());
  const int64_t t0 = 1'700'000'000'000'000;
  for (int k = 0; k < 10; ++k) {
    const int64_t t = t0 + k * 200000;
    for (int j = 0; j < 10; ++j) {
      TimedPose m{};
      m.utime = t + j * 20000;
      m.pose.x = 0.001f * static_cast<float>(j % 2);  // jitter, no motion
      s.on_odometry(m, m.utime);
    }
    s.on_scan(room_scan(t, 190000, 0.0), t);
  }
  EXPECT_TRUE(s.stationary());
  EXPECT_EQ(s.stats().scans_mapped, 1);
  s.finish(t0 + 2000000);
  s.finish(t0 + 2000000);
  int said = 0;
  for (const auto& w : rec.warnings) said += w.find("never moved") != std::string::npos;
  EXPECT_EQ(said, 1);

  // A robot that drives is not stationary.
  Recorder rec2;
  SlamSystem moving(p, rec2.outputs());
  for (int k = 0; k < 10; ++k) {
    const int64_t t = t0 + k * 200000;
    for (int j = 0; j < 10; ++j) {
      TimedPose m{};
      m.utime = t + j * 20000;
      m.pose.x = static_cast<float>(0.05 * k + 0.005 * j);
      moving.on_odometry(m, m.utime);
    }
    moving.on_scan(room_scan(t, 190000, 0.05 * k), t);
  }
  moving.finish(t0 + 2000000);
  EXPECT_FALSE(moving.stationary());
  for (const auto& w : rec2.warnings) EXPECT_EQ(w.find("never moved"), std::string::npos) << w;
}

TEST(SlamOffline, AWrongLidarChannelNamesTheLogsChannelsAndNoError) {
  SlamRunOptions opt;
  opt.channels.lidar = "NO_SUCH_LIDAR";
  opt.progress = false;
  SlamParams p;
  p.mode = SlamMode::kFullSlam;
  p.pf.num_particles = 10;
  testing::internal::CaptureStderr();
  const OfflineResult r = run_slam_offline(std::string(BOTLAB_DATA_DIR) + "/convex_10mx10m_5cm.log", opt, p);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(r.stats.scans_processed, 0);
  EXPECT_NE(err.find("no scan was read on channel NO_SUCH_LIDAR"), std::string::npos) << err;
  EXPECT_NE(err.find("LIDAR, "), std::string::npos) << err;      // the channels it has
  EXPECT_NE(err.find("ODOMETRY"), std::string::npos) << err;
  EXPECT_EQ(err.find("error vs"), std::string::npos) << err;     // no figure from no scan
  EXPECT_TRUE(r.summary["error"].is_null());
}

TEST(SlamOffline, MaxScansStopsAfterThatManyScansProcessed) {
  SlamRunOptions opt;
  opt.progress = false;
  opt.quiet = true;
  opt.max_scans = 7;
  SlamParams p;
  p.mode = SlamMode::kFullSlam;
  p.pf.num_particles = 10;
  const OfflineResult r = run_slam_offline(std::string(BOTLAB_DATA_DIR) + "/obstacle_10mx10m_5cm.log", opt, p);
  EXPECT_EQ(r.stats.scans_processed, 7);
  EXPECT_EQ(r.stats.scans_received, 7);
}

namespace {
// Mapping-only at the centre of the square room, turning in place at 1 rad/s with a half-turn scan (n beams
// over [-pi/2, pi/2]) every 0.2 s. The pose stream comes in bursts (stamped on arrival): the turn of the last
// 0.2 s in four poses stamped within 3 ms, and the scan arrives amid them (stamped between the second and
// third, the heading between theirs). A swept scan (span_us > 0) measures each beam at its own time from
// there; a scan stamped at once measures them all there. Returns the occupied cells more than 1.5 cells off
// every wall.
int misplaced_wall_cells(int64_t span_us) {
  SlamParams p;
  p.mode = SlamMode::kMappingOnly;
  p.map_grows = false;  // cell edges on multiples of the cell size, the walls on some of them
  SlamSystem s(p, SlamOutputs{});
  const int64_t t0 = 1'700'000'000'000'000, period = 200000;
  const double rate = 1.0;
  auto heading = [&](int64_t t) { return rate * 1e-6 * static_cast<double>(std::max<int64_t>(0, t - t0)); };
  const int n = 90;
  for (int k = 0; k <= 12; ++k) {
    const int64_t t = t0 + k * period;
    for (int j = 3; j >= 0; --j)
      s.on_pose(pose_msg(t - j * 1000, 0.0f, 0.0f, static_cast<float>(wrap_angle(heading(t - j * period / 4)))), t);
    const int64_t scan_t = t - 1500, measured_t = t - 3 * period / 8;
    ScanMessage m = scan_msg(scan_t, span_us, n);
    for (int i = 0; i < n; ++i) {
      m.thetas[i] = static_cast<float>(-0.5 * kPi + kPi * i / (n - 1));
      const double dir = heading(measured_t + (m.times[i] - scan_t)) - m.thetas[i];  // along pose.theta - theta
      m.ranges[i] = static_cast<float>(2.0 / std::max(std::fabs(std::cos(dir)), std::fabs(std::sin(dir))));
    }
    s.on_scan(m, t);
  }
  s.finish(t0 + 13 * period);
  EXPECT_GE(s.stats().scans_mapped, 12);
  const OccupancyGrid& map = s.map();
  const GridGeometry& g = map.geometry();
  int misplaced = 0, on_walls = 0;
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      if (map.value_or_unknown(cx, cy) <= 0) continue;
      const double x = g.origin_x + (cx + 0.5) * g.meters_per_cell, y = g.origin_y + (cy + 0.5) * g.meters_per_cell;
      const bool off = std::fabs(std::max(std::fabs(x), std::fabs(y)) - 2.0) > 1.5 * g.meters_per_cell;
      misplaced += off ? 1 : 0;
      on_walls += off ? 0 : 1;
    }
  EXPECT_GT(on_walls, 40) << "the walls are mapped";
  return misplaced;
}
}  // namespace

TEST(SlamSystem, AShortSweepBetweenPoseBurstsMapsAsWellAsAScanStampedAtOnce) {
  // A 13 ms sweep (a lidar sweeping half a turn, then pausing) is placed at its stamp and moved by the pose
  // stream's mean motion, not by the jump of the rest of the pose burst that falls inside the sweep.
  const int at_once = misplaced_wall_cells(0);
  const int swept = misplaced_wall_cells(13300);
  EXPECT_LE(swept, at_once) << "swept scans put " << swept << " wall cells off the walls, scans stamped at once "
                                << at_once;
}
