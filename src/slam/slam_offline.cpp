#include "slam/slam_offline.hpp"

#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <stdexcept>
#include <vector>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "common/progress_bar.hpp"
#include "common/time_utils.hpp"
#include "slam/slam_lcm.hpp"

namespace botlab {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

}  // namespace

OfflineStopSignals::OfflineStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
}

OfflineStopSignals::~OfflineStopSignals() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

int OfflineStopSignals::caught() { return g_stop_signal; }

OfflineResult run_slam_offline(const std::string& log_path, const SlamRunOptions& opt, SlamParams params) {
  configure_pose_echo(opt, &params);
  const OfflineStopSignals signals;
  LogReader reader(log_path);
  if (opt.quiet) reader.set_warning_sink([](const std::string&) {});
  std::unique_ptr<LogWriter> log;
  if (!opt.out_dir.empty()) log = open_slam_log(opt.out_dir);
  SlamSystem system(params, recording_outputs(opt, log.get()));

  // Time spent inside the SLAM system (mapping), apart from reading the log.
  double processing_s = 0.0;
  auto timed = [&processing_s](auto&& f) {
    const double t0 = monotonic_seconds();
    f();
    processing_s += monotonic_seconds() - t0;
  };
  const std::string pose_channel = opt.input_pose_channel();
  reader.on<lidar_t>(opt.channels.lidar, [&](const lidar_t& m, int64_t t) {
    if (opt.max_scans > 0 && system.stats().scans_received >= opt.max_scans) return;
    timed([&] { feed_lidar(system, m, t); });
  });
  // The channels the log has, to name them when the lidar channel is not among them.
  std::map<std::string, int64_t> channel_events;
  reader.on_any([&](const std::string& channel, const void*, int, int64_t) { ++channel_events[channel]; });
  // Ground truth for the error statistics of localization and SLAM (not part of the processing time).
  std::vector<TimedPose> truth;
  const bool estimating = params.mode != SlamMode::kMappingOnly;
  reader.on<pose_xyt_t>(pose_channel, [&](const pose_xyt_t& m, int64_t t) {
    if (estimating && pose_channel == opt.channels.true_pose) truth.push_back(timed_pose_from_msg(m));
    timed([&] { feed_pose(system, m, t); });
  });
  if (estimating && pose_channel != opt.channels.true_pose)
    reader.on<pose_xyt_t>(opt.channels.true_pose,
                          [&](const pose_xyt_t& m, int64_t) { truth.push_back(timed_pose_from_msg(m)); });
  if (opt.channels.odometry != pose_channel)
    reader.on<odometry_t>(opt.channels.odometry,
                          [&](const odometry_t& m, int64_t t) { timed([&] { feed_odometry(system, m, t); }); });

  ProgressBar bar(opt.progress && !opt.quiet);
  const double wall0 = monotonic_seconds();
  int64_t events = 0;
  // With max_scans, reading goes on until the last of them is processed (its odometry has come).
  const auto enough = [&] { return opt.max_scans > 0 && system.stats().scans_processed >= opt.max_scans; };
  while (signals.caught() == 0 && !enough() && reader.step()) {
    if ((++events & 63) == 0) bar.update(reader.progress(), system.stats().scans_processed, "scans");
  }
  const int stop_signal = signals.caught();
  timed([&] { system.finish(reader.stats().last_utime); });
  bar.update(1.0, system.stats().scans_processed, "scans");
  bar.done();
  const double wall_s = monotonic_seconds() - wall0;

  const LogReadStats& rs = reader.stats();
  if (estimating && system.stats().odometry_received == 0 && stop_signal == 0)
    throw std::runtime_error(log_path + ": no " + opt.channels.odometry + " message: " +
                             slam_mode_name(params.mode) + " needs odometry for its action model (" +
                             std::to_string(system.stats().scans_received) +
                             " lidar scans read; use --odometry-channel if it has another name)");
  const double duration_s = static_cast<double>(rs.last_utime - rs.first_utime) * 1e-6;
  OfflineResult r;
  r.stats = system.stats();
  r.summary = slam_summary(system);
  r.summary["input"] = log_path;
  r.summary["pose_channel"] = pose_channel;
  r.summary["log_duration_s"] = duration_s;
  r.summary["log_truncated"] = rs.truncated;
  // A run stopped by a signal mapped only the first part of the log; its outputs are complete for that part.
  r.summary["stopped_by_signal"] = stop_signal == 0 ? nlohmann::json(nullptr) : nlohmann::json(strsignal(stop_signal));
  r.summary["log_read_fraction"] = reader.progress();
  r.summary["processing_s"] = processing_s;
  r.summary["wall_s"] = wall_s;
  r.summary["ms_per_scan"] = r.stats.scans_processed > 0 ? 1e3 * processing_s / r.stats.scans_processed : 0.0;
  r.summary["real_time_factor"] = wall_s > 0 ? duration_s / wall_s : 0.0;
  r.summary["real_time_factor_processing"] = processing_s > 0 ? duration_s / processing_s : 0.0;
  add_trajectory_results(opt.out_dir, system, truth, &r.summary);
  if (!opt.out_dir.empty()) {
    log->close();  // slam.log is complete (and renamed) before the summary lists it
    write_slam_outputs(opt.out_dir, system, r.summary);
  }
  r.map = system.map();
  if (!opt.quiet) {
    if (stop_signal != 0)
      std::fprintf(stderr, "slam_main: stopped by %s after %.0f%% of the log\n", strsignal(stop_signal),
                   100.0 * reader.progress());
    std::fprintf(stderr, "slam_main: %lld scans in %.3f s (log %.1f s, real-time factor %.0f, %.3f ms/scan)%s%s\n",
                 static_cast<long long>(r.stats.scans_processed), wall_s, duration_s,
                 r.summary["real_time_factor"].get<double>(), r.summary["ms_per_scan"].get<double>(),
                 opt.out_dir.empty() ? "" : " -> ", opt.out_dir.c_str());
    if (r.stats.scans_received == 0) {
      std::string names;
      for (const auto& [name, count] : channel_events) names += (names.empty() ? "" : ", ") + name;
      std::fprintf(stderr, "slam_main: no scan was read on channel %s; %s has %s (--lidar-channel NAME)\n",
                   opt.channels.lidar.c_str(), log_path.c_str(),
                   names.empty() ? "no event" : ("the channels " + names).c_str());
    } else if (r.stats.scans_processed == 0) {
      std::fprintf(stderr, "slam_main: warning: no scan was mapped (%lld read on %s; poses on %s in %s?)\n",
                   static_cast<long long>(r.stats.scans_received), opt.channels.lidar.c_str(),
                   estimating ? opt.channels.odometry.c_str() : pose_channel.c_str(), log_path.c_str());
    }
    if (r.stats.scans_processed > 0 && r.summary.contains("error") && !r.summary["error"].is_null())
      std::fprintf(stderr, "slam_main: error vs %s: mean %.2f cm, RMSE %.2f cm, max %.2f cm, heading mean %.2f deg\n",
                   opt.channels.true_pose.c_str(), 100 * r.summary["error"]["mean_m"].get<double>(),
                   100 * r.summary["error"]["rmse_m"].get<double>(), 100 * r.summary["error"]["max_m"].get<double>(),
                   r.summary["error"]["mean_heading_deg"].get<double>());
  }
  return r;
}

}  // namespace botlab
