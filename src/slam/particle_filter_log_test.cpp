// Log replay: Monte Carlo localization on the shipped simulator logs (data/) and the real Mbot log
// (../shared), each on its map, from (0, 0, 0) with default settings, scored against TRUE_POSE.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "common/pose_buffer.hpp"
#include "slam/map_file.hpp"
#include "slam/particle_filter.hpp"

using namespace botlab;

namespace {
struct RealRun {
  double mean_pos = 0, max_pos = 0, mean_head = 0, mean_quality = 0;
  int scans = 0;
};
RealRun localize_log(const std::string& log, const std::string& map, const ParticleFilterParams& p, bool init_at_truth,
                     const ScanImportParams& import = {}) {
  std::vector<LaserScan> scans;
  PoseBuffer odom, truth;
  LogReader reader(log);
  reader.on<lidar_t>("LIDAR", [&](const lidar_t& m, int64_t) {
    LaserScan s;
    std::string err;
    if (scan_from_msg(m, import, &s, &err)) scans.push_back(std::move(s));
  });
  reader.on<odometry_t>("ODOMETRY", [&](const odometry_t& m, int64_t) { odom.add(timed_pose_from_msg(m)); });
  reader.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t& m, int64_t) { truth.add(timed_pose_from_msg(m)); });
  reader.run();
  RealRun r;
  if (scans.empty() || odom.empty() || truth.empty()) {
    ADD_FAILURE() << log << ": needs LIDAR, ODOMETRY and TRUE_POSE";
    return r;
  }
  ParticleFilter pf(p);
  pf.set_map(load_map(map));
  pf.initialize_at(init_at_truth ? truth.front().pose : Pose2D{});
  for (const LaserScan& s : scans) {
    const auto o0 = odom.at(s.start_utime()), o1 = odom.at(s.end_utime()), t = truth.at(s.end_utime());
    if (!o0 || !o1) continue;
    const Pose2D e = pf.update(s, *o0, *o1);
    if (!t) continue;
    const double pe = distance(e, *t);
    r.mean_pos += pe, r.max_pos = std::max(r.max_pos, pe);
    r.mean_head += std::fabs(angle_diff(e.theta, t->theta));
    r.mean_quality += pf.quality().best_log_likelihood_per_beam;
    ++r.scans;
  }
  if (r.scans > 0) r.mean_pos /= r.scans, r.mean_head /= r.scans, r.mean_quality /= r.scans;
  std::printf("  %s: %d scans, mean position error %.4f m, max %.4f m, mean heading error %.3f deg, "
              "mean quality %.3f (truth starts at %.3f %.3f %.3f)\n",
              log.c_str(), r.scans, r.mean_pos, r.max_pos, rad2deg(r.mean_head), r.mean_quality, truth.front().pose.x,
              truth.front().pose.y, truth.front().pose.theta);
  return r;
}
}  // namespace

// The real Mbot log (../shared, skipped without it): its own ODOMETRY on the course's map, scored
// against motion capture (TRUE_POSE).
TEST(ParticleFilter, LocalizesTheRealMbotLog) {
  const std::string dir = std::string(BOTLAB_SHARED_DIR) + "/botlab/";
  const std::string log = dir + "logs/sweep_drive_square_10mx10m_5cm.log";
  const std::string map = dir + "maps/drive_square_10mx10m_5cm.map";
  if (!std::filesystem::exists(log) || !std::filesystem::exists(map)) GTEST_SKIP() << "no " << log;
  // From (0, 0, 0), as slam_main does. The error against TRUE_POSE is dominated by the motion capture's
  // timing (it lags the robot's clock by a variable delay: shifting it in time fits the scans better,
  // and the estimate always fits them better than TRUE_POSE does) and an offset of its frame from the
  // map's at rest; the estimate hardly changes with the filter's parameters. So this checks a loose bound
  // on the error and that the scans fit well.
  const RealRun r = localize_log(log, map, {}, false);
  EXPECT_GT(r.scans, 100);
  EXPECT_LT(r.mean_pos, 0.15);
  EXPECT_GT(r.mean_quality, 1.4);
  // This log's utime stamps the END of each revolution: spreading the beams over the period before it
  // fits the scans markedly better (a higher mean log p per beam). Compared with the single-Gaussian
  // motion noise: the default's wide samples let the cloud follow scans placed by either convention,
  // which blurs the comparison of the conventions (not their accuracy, checked with the defaults).
  ScanImportParams ends;
  ends.start_offset_s = -1.0;
  const RealRun e = localize_log(log, map, {}, false, ends);
  EXPECT_LT(e.mean_pos, 0.15);
  ParticleFilterParams narrow;
  narrow.action.wide_fraction = 0.0;
  const RealRun rn = localize_log(log, map, narrow, false), en = localize_log(log, map, narrow, false, ends);
  EXPECT_GT(en.mean_quality, rn.mean_quality + 0.15);
}

// The shipped simulator logs (data/, made by scripts/make_logs.sh), on their maps, default settings,
// from (0, 0, 0): the localization targets (mean <= 3 cm, max <= 10 cm, mean heading <= 1.5 degrees).
TEST(ParticleFilter, ShippedSimulatorLogsLocalizeWithinTheTargets) {
  int ran = 0;
  for (const std::string name : {"obstacle_10mx10m_5cm", "drive_square_10mx10m_5cm"}) {
    const std::string log = std::string(BOTLAB_DATA_DIR) + "/" + name + ".log";
    const std::string map = std::string(BOTLAB_DATA_DIR) + "/" + name + ".map";
    if (!std::filesystem::exists(log) || !std::filesystem::exists(map)) continue;
    const RealRun r = localize_log(log, map, {}, false);
    EXPECT_GT(r.scans, 100) << name;
    EXPECT_LE(r.mean_pos, 0.03) << name;
    EXPECT_LE(r.max_pos, 0.10) << name;
    EXPECT_LE(rad2deg(r.mean_head), 1.5) << name;
    ++ran;
  }
  if (ran == 0) GTEST_SKIP() << "no shipped logs in " << BOTLAB_DATA_DIR;
}
