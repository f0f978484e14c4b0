#include "planning/lcm_exploration_node.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>

#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/exploration_status_t.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_subscribe.hpp"
#include "common/stream_clock.hpp"
#include "common/time_utils.hpp"
#include "planning/exploration_status_msg.hpp"
#include "planning/path_msg.hpp"
#include "slam/occupancy_grid_msg.hpp"

namespace botlab {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_explore_signal(int) { g_stop = true; }

// Feeds SLAM_MAP / SLAM_POSE to the state machine and publishes what each update returns.
struct ExploreHandler {
  lcm::LCM* lcm = nullptr;
  const ExplorationRunOptions* opt = nullptr;
  MotionPlanner* planner = nullptr;
  Exploration* ex = nullptr;
  OccupancyGrid grid;
  Pose2D pose;
  bool has_pose = false;
  int64_t last_msg_utime = 0;     // message clock: the newest utime seen
  bool has_map = false;
  int64_t last_map_fed_utime = 0; // when the state machine last got a map (message clock)
  double last_publish_wall = -1e9;
  ExplorationState last_state = ExplorationState::kInitializing;
  // SLAM_MAP / SLAM_POSE stamps (common/stream_clock.hpp): the state machine runs on the message clock, so
  // one stamp from the far future taken as its newest time would stall every timer it keeps.
  ChannelClocks clocks;

  bool stamp_ok(const std::string& channel, int64_t utime, const char* what) {
    const StampVerdict v = clocks.check(channel, utime, utime_now());
    if (v == StampVerdict::kRestart) {
      last_msg_utime = utime;  // the message clock restarted: follow it
      last_map_fed_utime = utime;
    }
    if (v != StampVerdict::kOutlier) return true;
    if (clocks.clock(channel)->outliers() == 1 && !opt->quiet)
      std::cerr << "motion_planner: ignoring a " << what << " on " << channel << " stamped " << utime
                << ", far from the stream's recent stamps (further ones are ignored silently)\n";
    return false;
  }

  void publish_status(const ExplorationStatus& s) {
    const exploration_status_t msg = exploration_status_to_msg(s, opt->team_number);
    lcm->publish(opt->channels.exploration_status, &msg);
    last_publish_wall = monotonic_seconds();
  }
  void handle(const ExplorationStep& step) {
    if (!opt->quiet)
      for (const auto& e : step.events) std::fprintf(stderr, "motion_planner: %s\n", e.c_str());
    if (step.publish_path) {
      const robot_path_t msg = path_to_msg(step.path, step.status.utime);
      lcm->publish(opt->channels.controller_path, &msg);
    }
    publish_status(step.status);
    if (step.status.state != last_state && !opt->quiet) {
      std::fprintf(stderr, "motion_planner: state %s%s%s\n", to_string(step.status.state),
                   step.status.reason.empty() ? "" : ": ", step.status.reason.c_str());
    }
    last_state = step.status.state;
  }
  void on_map(const occupancy_grid_t& m) {
    if (!stamp_ok(opt->channels.slam_map, m.utime, "map")) return;
    std::string error;
    if (!grid_from_msg(m, &grid, &error)) {
      std::cerr << "motion_planner: ignoring a bad map on " << opt->channels.slam_map << ": " << error << "\n";
      return;
    }
    last_msg_utime = std::max(last_msg_utime, m.utime);
    has_map = true;
    last_map_fed_utime = last_msg_utime;
    handle(ex->update(last_msg_utime, has_pose ? &pose : nullptr, &grid));
  }
  void on_pose(const pose_xyt_t& m) {
    const TimedPose p = timed_pose_from_msg(m);
    if (!std::isfinite(p.pose.x) || !std::isfinite(p.pose.y) || !std::isfinite(p.pose.theta)) {
      std::cerr << "motion_planner: ignoring a non-finite pose on " << opt->channels.slam_pose << "\n";
      return;
    }
    if (!stamp_ok(opt->channels.slam_pose, m.utime, "pose")) return;
    pose = p.pose;
    has_pose = true;
    last_msg_utime = std::max(last_msg_utime, p.utime);
    // Full SLAM maps only scans taken after the robot moved, so a robot standing at a frontier goal gets
    // no new map, and the state machine judges a reached goal on a map newer than the arrival. The latest
    // map is still the current one: hand it over again after opt->map_refeed_s without a new map.
    const bool refeed = has_map && last_msg_utime - last_map_fed_utime >= seconds_to_utime(opt->map_refeed_s);
    if (refeed) last_map_fed_utime = last_msg_utime;
    handle(ex->update(last_msg_utime, &pose, refeed ? &grid : nullptr));
  }
};


}  // namespace

int run_exploration_live(const std::string& lcm_url, const ExplorationRunOptions& opt, const ExploreSettings& settings) {
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    std::cerr << "motion_planner: cannot open LCM at " << lcm_url << "\n";
    return 1;
  }
  MotionPlanner planner(settings.planner);
  Exploration ex(settings.exploration, [&planner](const Pose2D& s, const Pose2D& g, const OccupancyGrid& m) {
    const PlannedPath p = planner.plan_on(m, s, g);
    return PathQueryResult{p.result.found(), p.poses, p.result.message};
  });
  ExploreHandler h;
  h.lcm = &lcm;
  h.opt = &opt;
  h.planner = &planner;
  h.ex = &ex;
  const ChannelNames& ch = opt.channels;
  // CheckedSubscriber: a message that does not decode is skipped, not thrown out of handle().
  CheckedSubscriber sub(lcm);
  sub.subscribe<occupancy_grid_t>(ch.slam_map, [&h](const occupancy_grid_t& m, const std::string&) { h.on_map(m); });
  sub.subscribe<pose_xyt_t>(ch.slam_pose, [&h](const pose_xyt_t& m, const std::string&) { h.on_pose(m); });
  g_stop = false;
  std::signal(SIGINT, on_explore_signal);
  std::signal(SIGTERM, on_explore_signal);
  if (!opt.quiet)
    std::cerr << "motion_planner: exploring on " << lcm_url << " (" << ch.slam_map << " + " << ch.slam_pose << " -> "
              << ch.exploration_status << " + " << ch.controller_path << "); Ctrl-C to stop\n";
  const double t0 = monotonic_seconds();
  const double idle_period = opt.idle_status_hz > 0 ? 1.0 / opt.idle_status_hz : 1e9;
  double finished_at = -1.0;
  while (!g_stop) {
    if (lcm.handleTimeout(50) < 0) {
      if (g_stop) break;  // a signal interrupted the wait
      std::cerr << "motion_planner: LCM receive failed\n";
      return 1;
    }
    const double now = monotonic_seconds();
    // Idle: no message for a while (nothing arrived yet, or the inputs stopped): repeat the status so a late
    // listener (the script, the viewer) sees it. Stamped with the message clock once there is one.
    if (now - h.last_publish_wall >= idle_period) {
      ExplorationStatus s = ex.status();
      s.utime = h.last_msg_utime > 0 ? h.last_msg_utime : utime_now();
      h.publish_status(s);
    }
    if (ex.finished() && finished_at < 0) finished_at = now;
    if (opt.exit_when_done && finished_at >= 0 && now - finished_at >= opt.linger_s) {
      h.publish_status(ex.status());
      return ex.state() == ExplorationState::kCompleted ? 0 : 3;
    }
    if (opt.timeout_s > 0.0 && now - t0 > opt.timeout_s) {
      if (!opt.quiet) std::cerr << "motion_planner: timeout after " << opt.timeout_s << " s\n";
      return ex.finished() ? (ex.state() == ExplorationState::kCompleted ? 0 : 3) : 4;
    }
  }
  return 0;
}

}  // namespace botlab
