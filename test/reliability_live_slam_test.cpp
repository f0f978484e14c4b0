// Hostile live messages through slam_main (LCM, ttl=0, ports 7820-7829): the shipped drive_square log is
// published by the test at 2x, with one kind of lie told on the way, and the SLAM_POSE slam_main
// publishes is scored against the log's TRUE_POSE.
//  - a LIDAR or an ODOMETRY stamped 2^62 us (or a random body that decodes) must not stop SLAM: it is an
//    outlier, counted, and the poses go on after it;
//  - a replayed log (the stamps start again from the beginning) is a restart, followed;
//  - scans whose num_ranges is smaller than the arrays sent are refused, and do not corrupt the estimate;
//  - 12 s of scans without a valid beam: SLAM_POSE follows the robot by odometry, never frozen.
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/lcm_subscribe.hpp"
#include "reliability_live.hpp"
#include "test_process.hpp"

using namespace botlab;
using namespace botlab_test;
namespace fs = std::filesystem;

namespace {

const std::string kLog = BOTLAB_DATA_DIR "/drive_square_10mx10m_5cm.log";
const std::string kMap = BOTLAB_DATA_DIR "/drive_square_10mx10m_5cm.map";
constexpr double kSpeed = 2.0;  // the load tests play at kLoadSpeed
constexpr double kLoadSpeed = 4.0;
// SLAM_POSE carries its scan's utime; the simulator stamps a scan with its last beam's time, where the
// pose holds.
constexpr int64_t kPoseOffsetUs = 0;

// RELIABILITY_LIVE_BIN_DIR runs another build's executables (to show a test failing on older code).
std::string exe(const std::string& name) {
  const char* dir = std::getenv("RELIABILITY_LIVE_BIN_DIR");
  return dir != nullptr ? std::string(dir) + "/" + name : bin_path(name);
}

std::string url(int port) { return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0"; }

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct LiveRun {
  std::vector<TimedPose> poses;  // SLAM_POSE received
  nlohmann::json summary;
  int exit_code = -1;
};

std::vector<std::string> localization_args() {
  return {"--localization-only", kMap, "--num-particles", "300"};
}

// slam_main on `port` with `mode_args`, fed `events` through `hook`; stopped by SIGINT once its poses stop.
LiveRun run_slam(int port, const std::string& name, const std::vector<std::string>& mode_args,
                 const std::vector<LogEvent>& events, const HookFn& hook, const std::vector<std::string>& extra = {},
                 double speed = kSpeed) {
  LiveRun r;
  lcm::LCM lcm(url(port));
  EXPECT_TRUE(lcm.good());
  ReceivedPoses got;
  CheckedSubscriber sub(lcm);
  sub.set_warning_sink([](const std::string&) {});
  sub.subscribe<pose_xyt_t>("SLAM_POSE", [&](const pose_xyt_t& m, const std::string&) { got.add(m); });
  Receiver rx(lcm);
  const std::string dir = ::testing::TempDir() + "/reliability_live_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = dir + ".stderr";
  std::vector<std::string> args = {exe("slam_main"), "--lcm-url", url(port), "--out", dir};
  args.insert(args.end(), mode_args.begin(), mode_args.end());
  args.insert(args.end(), extra.begin(), extra.end());
  ChildProcess slam(args, {}, out);
  EXPECT_TRUE(slam.started());
  // It prints this line once subscribed.
  EXPECT_TRUE(wait_until([&] { return read_file(out).find("Ctrl-C to stop") != std::string::npos; },
                         std::chrono::seconds(20)))
      << read_file(out);
  play(lcm, events, speed, hook);
  // Until the poses stop coming (the last scans processed), bounded.
  std::size_t n = got.size();
  for (int i = 0; i < 100; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const std::size_t m = got.size();
    if (m == n) break;
    n = m;
  }
  slam.signal(SIGINT);
  r.exit_code = slam.wait_for(std::chrono::seconds(60));
  r.poses = got.copy();
  if (fs::exists(dir + "/summary.json")) r.summary = nlohmann::json::parse(read_file(dir + "/summary.json"));
  std::printf("%s: %zu SLAM_POSE received, exit %d\n", name.c_str(), r.poses.size(), r.exit_code);
  return r;
}

int64_t count_lidar(const std::vector<LogEvent>& ev, int64_t from, int64_t to) {
  int64_t n = 0;
  for (const LogEvent& e : ev) n += e.channel == "LIDAR" && e.utime >= from && e.utime < to;
  return n;
}

int64_t json_int(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) ? j[key].get<int64_t>() : -1;
}

bool have_data() { return fs::exists(kLog) && fs::exists(kMap); }

// The poses received with stamps in [from, to) must be a good share of the scans there (a slow machine, a
// sanitizer build, drops scans it cannot keep up with) and within `mean`/`max` of the truth.
void expect_tracking(const LiveRun& r, const std::vector<LogEvent>& ev, const PoseBuffer& truth, int64_t from,
                     int64_t to, double mean_m, double max_m, const char* what) {
  const PoseErrors e = pose_errors(r.poses, truth, from, to, kPoseOffsetUs);
  const int64_t scans = count_lidar(ev, from, to);
  std::printf("%s: %d poses for %lld scans, error mean %.3f m, max %.3f m\n", what, e.count,
              static_cast<long long>(scans), e.mean_m, e.max_m);
  EXPECT_GE(e.count, scans / 4) << what << ": SLAM_POSE stopped";
  EXPECT_LE(e.mean_m, mean_m) << what;
  EXPECT_LE(e.max_m, max_m) << what;
}

}  // namespace

// One LIDAR stamped 2^62 us a third of the way in: before, every later scan was "not after the
// previous scan" and SLAM_POSE stopped for good.
TEST(ReliabilityLiveSlam, AScanFromTheFarFutureDoesNotStopSlam) {
  if (!have_data()) GTEST_SKIP() << "no shipped drive_square log";
  const auto ev = load_events(kLog, {"LIDAR", "ODOMETRY", "TRUE_POSE"}, 24.0);
  const PoseBuffer truth = truth_of(ev);
  const int64_t inject_at = ev.front().utime + 8'000'000;
  bool sent = false;
  const LiveRun r = run_slam(7820, "far_future_scan", localization_args(), ev, [&](LogEvent& e, const SendFn& send) {
    lidar_t m;
    if (!sent && e.channel == "LIDAR" && e.utime >= inject_at && decode_event(e, &m)) {
      m.utime = int64_t{1} << 62;
      send("LIDAR", encode_msg(m));
      sent = true;
    }
    return true;
  });
  ASSERT_TRUE(sent);
  EXPECT_EQ(r.exit_code, 0);
  expect_tracking(r, ev, truth, inject_at + 1'000'000, ev.back().utime, 0.05, 0.15, "after a scan stamped 2^62");
  EXPECT_GE(json_int(r.summary, "scans_stamp_outliers") + json_int(r.summary, "scans_rejected"), 1) << r.summary.dump();
}

// One ODOMETRY stamped 2^62 us, and bursts of random bodies with ODOMETRY's fingerprint (they decode):
// before, the first was taken as an odometry reset and every later message dropped, the pose frozen.
TEST(ReliabilityLiveSlam, OdometryFromTheFarFutureOrRandomBodiesDoNotFreezeThePose) {
  if (!have_data()) GTEST_SKIP() << "no shipped drive_square log";
  const auto ev = load_events(kLog, {"LIDAR", "ODOMETRY", "TRUE_POSE"}, 24.0);
  const PoseBuffer truth = truth_of(ev);
  const int64_t inject_at = ev.front().utime + 8'000'000;
  std::mt19937 rng(17);
  int sent = 0;
  const LiveRun r = run_slam(7821, "far_future_odometry", localization_args(), ev, [&](LogEvent& e, const SendFn& send) {
    odometry_t m;
    if (e.channel == "ODOMETRY" && e.utime >= inject_at && decode_event(e, &m)) {
      if (sent == 0) {
        m.utime = int64_t{1} << 62;
        send("ODOMETRY", encode_msg(m));
        ++sent;
      } else if (sent < 40 && rng() % 10 == 0) {
        std::vector<uint8_t> b = e.data;  // the fingerprint kept, the body random
        for (std::size_t i = 8; i < b.size(); ++i) b[i] = static_cast<uint8_t>(rng());
        send("ODOMETRY", b);
        ++sent;
      }
    }
    return true;
  });
  ASSERT_GE(sent, 20);
  EXPECT_EQ(r.exit_code, 0);
  expect_tracking(r, ev, truth, inject_at + 1'000'000, ev.back().utime, 0.05, 0.15,
                  "after odometry stamped 2^62 and random bodies");
  EXPECT_GE(json_int(r.summary, "odometry_stamp_outliers") + json_int(r.summary, "odometry_rejected"), 1)
      << r.summary.dump();
}

// The log played again from its start right after it ends (lcm-logplayer restarted, a replayed run):
// the stamps go back by the log's length. That is a restart, to be followed after a short confirmation.
TEST(ReliabilityLiveSlam, AReplayedLogIsARestartAndIsFollowed) {
  if (!have_data()) GTEST_SKIP() << "no shipped drive_square log";
  const auto once = load_events(kLog, {"LIDAR", "ODOMETRY", "TRUE_POSE"}, 12.0);
  std::vector<LogEvent> ev = once;
  const int64_t length = once.back().utime - once.front().utime + 20'000;
  for (LogEvent e : once) {
    e.utime += length;  // the second pass comes later in time, its stamps are the first pass's
    ev.push_back(std::move(e));
  }
  const LiveRun r = run_slam(7822, "replayed", localization_args(), ev, {});
  EXPECT_EQ(r.exit_code, 0);
  // Poses of the second pass: stamps of the first pass that arrive after its end. The robot is back at
  // the log's start, the filter where the first pass left it (the restart is taken as no motion), so
  // only the count is checked.
  std::size_t second = 0;
  bool ended_first = false;
  for (std::size_t i = 1; i < r.poses.size(); ++i) {
    if (r.poses[i].utime < r.poses[i - 1].utime) ended_first = true;
    if (ended_first) ++second;
  }
  const int64_t scans = count_lidar(once, once.front().utime, once.back().utime + 1);
  std::printf("replayed: %zu poses in the second pass of %lld scans\n", second, static_cast<long long>(scans));
  EXPECT_TRUE(ended_first);
  EXPECT_GE(static_cast<int64_t>(second), scans / 4) << "the second pass was not followed";
  EXPECT_GE(json_int(r.summary, "stream_restarts"), 2) << r.summary.dump();
}

// Scans sent with num_ranges smaller than their arrays (each array then decodes from the previous one's
// bytes: ranges read as angles) for 4 s in full SLAM: refused, the map and the estimate stay good.
TEST(ReliabilityLiveSlam, ScansWithASmallerNumRangesAreRefused) {
  if (!have_data()) GTEST_SKIP() << "no shipped drive_square log";
  const auto ev = load_events(kLog, {"LIDAR", "ODOMETRY", "TRUE_POSE"}, 30.0);
  const PoseBuffer truth = truth_of(ev);
  const int64_t from = ev.front().utime + 6'000'000, to = from + 4'000'000;
  int lied = 0;
  const LiveRun r = run_slam(7823, "short_num_ranges", {}, ev, [&](LogEvent& e, const SendFn&) {
    if (e.channel == "LIDAR" && e.utime >= from && e.utime < to && e.data.size() >= 20) {
      const int32_t smaller = 100;  // of 360
      for (int i = 0; i < 4; ++i) e.data[16 + i] = static_cast<uint8_t>(static_cast<uint32_t>(smaller) >> (24 - 8 * i));
      ++lied;
    }
    return true;
  });
  ASSERT_GE(lied, 15);
  EXPECT_EQ(r.exit_code, 0);
  expect_tracking(r, ev, truth, to + 1'000'000, ev.back().utime, 0.05, 0.15, "full SLAM after misaligned scans");
}

// 12 s of scans without a valid beam (all NaN, then all zero) while the robot drives: SLAM_POSE must follow
// it (odometry), not be republished frozen.
TEST(ReliabilityLiveSlam, ScansWithoutAValidBeamLeaveThePoseFollowingOdometry) {
  if (!have_data()) GTEST_SKIP() << "no shipped drive_square log";
  const auto ev = load_events(kLog, {"LIDAR", "ODOMETRY", "TRUE_POSE"}, 30.0);
  const PoseBuffer truth = truth_of(ev);
  const int64_t from = ev.front().utime + 8'000'000, to = from + 12'000'000;
  const double moved = distance(*truth.at(from), *truth.at(to));
  int blank = 0;
  const LiveRun r = run_slam(7824, "no_valid_beam", {}, ev, [&](LogEvent& e, const SendFn&) {
    lidar_t m;
    if (e.channel == "LIDAR" && e.utime >= from && e.utime < to && decode_event(e, &m)) {
      const float v = e.utime < from + 6'000'000 ? std::numeric_limits<float>::quiet_NaN() : 0.0f;
      for (float& x : m.ranges) x = v;
      e.data = encode_msg(m);
      ++blank;
    }
    return true;
  });
  ASSERT_GE(blank, 50);
  ASSERT_GT(moved, 0.5) << "the robot should drive during the blank scans";
  EXPECT_EQ(r.exit_code, 0);
  // Odometry alone over 12 s: a drift of centimetres in the simulator, far less than the distance driven.
  expect_tracking(r, ev, truth, from, to, 0.15, 0.3, "full SLAM during 12 s of scans without a beam");
  expect_tracking(r, ev, truth, to + 1'000'000, ev.back().utime, 0.1, 0.3, "full SLAM after them");
  EXPECT_GE(json_int(r.summary, "scans_without_returns"), blank / 2) << r.summary.dump();
}

// Live localization on a machine that cannot keep up (the whole log at 4x or 8x): the node must drop
// scans, not degrade the estimate; every scan it processes is paired with the odometry of its own time.
// The error is measured on the SLAM_POSE received, against the log's own TRUE_POSE, and by slam_main's
// summary (against the TRUE_POSE it received).
namespace {

struct LoadResult {
  PoseErrors errors;
  int64_t scans = 0, dropped = 0;
  double summary_mean_m = -1.0;
};

LoadResult run_loaded(int port, const std::string& name, const std::vector<std::string>& extra, int hog_threads) {
  LoadResult res;
  const auto ev = load_events(kLog, {"LIDAR", "ODOMETRY", "TRUE_POSE"});
  const PoseBuffer truth = truth_of(ev);
  std::atomic<bool> hog_stop{false};
  std::vector<std::thread> hogs;
  for (int i = 0; i < hog_threads; ++i)
    hogs.emplace_back([&hog_stop] {
      volatile uint64_t x = 0;
      while (!hog_stop) x = x + 1;  // bounded: stopped when the run ends
    });
  const LiveRun r =
      run_slam(port, name, {"--localization-only", kMap, "--num-particles", "1000"}, ev, {}, extra, kLoadSpeed);
  hog_stop = true;
  for (std::thread& t : hogs) t.join();
  res.errors = pose_errors(r.poses, truth, ev.front().utime, ev.back().utime + 1, kPoseOffsetUs);
  res.scans = count_lidar(ev, ev.front().utime, ev.back().utime + 1);
  res.dropped = json_int(r.summary, "scans_dropped_busy");
  if (r.summary.is_object() && r.summary["error"].is_object()) res.summary_mean_m = r.summary["error"]["mean_m"].get<double>();
  std::printf("%s: %d poses for %lld scans (%lld dropped by the node), error mean %.2f cm, max %.2f cm; "
              "summary mean %.2f cm\n",
              name.c_str(), res.errors.count, static_cast<long long>(res.scans), static_cast<long long>(res.dropped),
              100 * res.errors.mean_m, 100 * res.errors.max_m, 100 * res.summary_mean_m);
  return res;
}

void expect_localization_targets(const LoadResult& r) {
  EXPECT_GE(r.errors.count, r.scans / 10) << "too few poses";
  EXPECT_LE(r.errors.mean_m, 0.03);
  EXPECT_LE(r.errors.max_m, 0.10);
  EXPECT_GE(r.summary_mean_m, 0.0);
  EXPECT_LE(r.summary_mean_m, 0.03);
}

}  // namespace

// A deterministic slow machine: every processed scan costs 120 ms more on the CPU while scans arrive every
// 50 ms (4x). Most scans must be dropped (counted), and the estimate stays within the localization targets.
TEST(ReliabilityLiveLoad, LocalizationThatCannotKeepUpDropsScansNotAccuracy) {
  if (!have_data()) GTEST_SKIP() << "no shipped drive_square log";
  const LoadResult r = run_loaded(7825, "load_throttled", {"--busy-ms-per-scan", "120"}, 0);
  EXPECT_GE(r.dropped, r.scans / 3) << "the throttle should make the node drop scans";
  expect_localization_targets(r);
}

// The same beside CPU hogs started by the test (two per core, for the run's length).
TEST(ReliabilityLiveLoad, LocalizationBesideCpuHogsKeepsItsAccuracy) {
  if (!have_data()) GTEST_SKIP() << "no shipped drive_square log";
  const int hogs = 2 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const LoadResult r = run_loaded(7826, "load_hogs", {}, hogs);
  expect_localization_targets(r);
}
