#include "slam/lcm_slam_node.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <deque>
#include <iostream>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_subscribe.hpp"
#include "common/stream_clock.hpp"
#include "common/time_utils.hpp"
#include "slam/slam_lcm.hpp"

namespace botlab {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

// Hands the subscribed messages to the system (slam_lcm.hpp) with their receive times, timing its work.
struct Handler {
  SlamSystem* system;
  double processing_s = 0.0;
  int64_t first_utime = 0, last_utime = 0;
  template <class F>
  void timed(F&& f) {
    const int64_t now = utime_now();
    if (first_utime == 0) first_utime = now;
    last_utime = now;
    const double t0 = monotonic_seconds();
    f(now);
    processing_s += monotonic_seconds() - t0;
  }
};

}  // namespace

int run_slam_live(const std::string& lcm_url, const SlamRunOptions& opt, SlamParams params, const SlamLiveOptions& live) {
  configure_pose_echo(opt, &params);
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    std::cerr << "slam_main: cannot open LCM at " << lcm_url << "\n";
    return 1;
  }
  std::unique_ptr<LogWriter> log;
  if (!opt.out_dir.empty()) log = open_slam_log(opt.out_dir);
  SlamMessageOutputs publish;
  const ChannelNames ch = opt.channels;
  publish.pose = [&lcm, ch](const pose_xyt_t& m, int64_t) { lcm.publish(ch.slam_pose, &m); };
  publish.map = [&lcm, ch](const occupancy_grid_t& m, int64_t) { lcm.publish(ch.slam_map, &m); };
  publish.particles = [&lcm, ch](const particles_t& m, int64_t) { lcm.publish(ch.slam_particles, &m); };
  SlamSystem system(params, recording_outputs(opt, log.get(), publish));

  Handler h{&system};
  const std::string pose_channel = opt.input_pose_channel();
  // CheckedSubscriber (common/lcm_subscribe.hpp) skips messages that do not decode instead of letting
  // lcm-gen's decode throw out of handle().
  CheckedSubscriber sub(lcm);
  if (opt.quiet) sub.set_warning_sink([](const std::string&) {});
  // Scans wait here with their receive times until the socket is drained (see SlamLiveOptions).
  std::deque<std::pair<lidar_t, int64_t>> scans;
  sub.subscribe<lidar_t>(ch.lidar, [&](const lidar_t& m, const std::string&) { scans.emplace_back(m, utime_now()); });
  auto process_newest_scan = [&]() {
    while (scans.size() > 1) {
      const auto& s = scans.front();
      h.timed([&](int64_t) { feed_lidar_dropped(system, s.first, s.second); });
      scans.pop_front();
    }
    if (scans.empty()) return;
    const auto& s = scans.front();
    h.timed([&](int64_t) { feed_lidar(system, s.first, s.second); });
    scans.pop_front();
    if (live.busy_ms_per_scan > 0.0) {
      const double until = monotonic_seconds() + 1e-3 * live.busy_ms_per_scan;
      while (monotonic_seconds() < until) {
      }
    }
  };
  sub.subscribe<pose_xyt_t>(pose_channel, [&](const pose_xyt_t& m, const std::string&) {
    h.timed([&](int64_t t) { feed_pose(system, m, t); });
  });
  std::vector<TimedPose> truth;  // TRUE_POSE, for the error statistics of localization and SLAM
  StreamClock truth_clock;       // its stamps checked like the inputs' (common/stream_clock.hpp)
  const bool estimating = params.mode != SlamMode::kMappingOnly;
  if (estimating && ch.true_pose != pose_channel)
    sub.subscribe<pose_xyt_t>(ch.true_pose, [&](const pose_xyt_t& m, const std::string&) {
      if (truth_clock.check(m.utime, utime_now()) != StampVerdict::kOutlier) truth.push_back(timed_pose_from_msg(m));
    });
  if (ch.odometry != pose_channel)
    sub.subscribe<odometry_t>(ch.odometry, [&](const odometry_t& m, const std::string&) {
      h.timed([&](int64_t t) { feed_odometry(system, m, t); });
    });

  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!opt.quiet)
    std::cerr << "slam_main: " << slam_mode_name(params.mode) << " on " << lcm_url << " (" << ch.lidar << " + "
              << (estimating ? ch.odometry : pose_channel) << " -> " << ch.slam_map << "); Ctrl-C to stop\n";
  const double wall0 = monotonic_seconds();
  bool failed = false;
  while (!g_stop && !failed) {
    // Everything the socket holds first (cheap), then one scan: the newest.
    for (int handled = 0; handled < live.max_drain_messages && !g_stop; ++handled) {
      const int r = lcm.handleTimeout(scans.empty() && handled == 0 ? 100 : 0);
      if (r < 0 && !g_stop) {  // a signal interrupting the wait is not a failure
        std::cerr << "slam_main: LCM receive failed\n";
        failed = true;
      }
      if (r <= 0) break;
    }
    process_newest_scan();
  }
  process_newest_scan();
  const double f0 = monotonic_seconds();
  system.finish(utime_now());
  h.processing_s += monotonic_seconds() - f0;
  const double wall_s = monotonic_seconds() - wall0;
  const double duration_s = static_cast<double>(h.last_utime - h.first_utime) * 1e-6;
  nlohmann::json summary = slam_summary(system);
  summary["input"] = lcm_url;
  summary["pose_channel"] = pose_channel;
  summary["input_duration_s"] = duration_s;
  summary["processing_s"] = h.processing_s;
  summary["wall_s"] = wall_s;
  summary["ms_per_scan"] =
      system.stats().scans_processed > 0 ? 1e3 * h.processing_s / system.stats().scans_processed : 0.0;
  summary["real_time_factor_processing"] = h.processing_s > 0 ? duration_s / h.processing_s : 0.0;
  int rc = 0;
  try {
    add_trajectory_results(opt.out_dir, system, truth, &summary);
  } catch (const std::exception& e) {
    std::cerr << "slam_main: " << e.what() << "\n";
    rc = 1;
  }
  if (!opt.out_dir.empty()) {
    try {
      log->close();  // slam.log is renamed into place before the summary lists it
      write_slam_outputs(opt.out_dir, system, summary);
    } catch (const std::exception& e) {
      std::cerr << "slam_main: " << e.what() << "\n";
      rc = 1;
    }
  }
  if (!opt.quiet)
    std::fprintf(stderr, "slam_main: stopped after %lld scans (%.3f ms/scan)%s%s\n",
                 static_cast<long long>(system.stats().scans_processed), summary["ms_per_scan"].get<double>(),
                 opt.out_dir.empty() ? "" : ", outputs in ", opt.out_dir.c_str());
  return rc;
}

}  // namespace botlab
