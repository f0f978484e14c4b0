#include "planning/lcm_motion_planner.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_subscribe.hpp"
#include "common/stream_clock.hpp"
#include "common/time_utils.hpp"
#include "planning/path_msg.hpp"
#include "slam/occupancy_grid_msg.hpp"

namespace botlab {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

// Receives the subscribed messages, hands them to the planner, publishes what it returns.
struct Handler {
  lcm::LCM* lcm;
  const MotionPlannerRunOptions* opt;
  MotionPlanner* planner;
  OccupancyGrid grid;
  int published = 0;
  // SLAM_MAP and SLAM_POSE stamps (common/stream_clock.hpp): a message stamped far from its stream's recent
  // ones is not planned on (a pose from the far future at the goal would end the plan, one elsewhere would
  // start the path there).
  ChannelClocks clocks;

  bool stamp_ok(const std::string& channel, int64_t utime, const char* what) {
    if (clocks.check(channel, utime, utime_now()) != StampVerdict::kOutlier) return true;
    if (clocks.clock(channel)->outliers() == 1 && !opt->quiet)
      std::cerr << "motion_planner: ignoring a " << what << " on " << channel << " stamped " << utime
                << ", far from the stream's recent stamps (further ones are ignored silently)\n";
    return false;
  }

  void publish(const std::optional<PlannedPath>& p) {
    if (!p) return;
    const robot_path_t msg = path_to_msg(p->poses, utime_now());
    lcm->publish(opt->channels.controller_path, &msg);
    ++published;
    if (opt->quiet) return;
    const PlanResult& r = p->result;
    if (r.found()) {
      std::fprintf(stderr, "motion_planner: %s: path of %zu poses, %.3f m (%s%s)\n", to_string(p->reason),
                   p->poses.size(), path_length(p->poses), to_string(r.status),
                   r.start_recovered ? ", start recovered" : "");
      if (r.start_recovered) std::fprintf(stderr, "motion_planner:   %s\n", r.message.c_str());
    } else {
      std::fprintf(stderr, "motion_planner: %s: no path (%s): %s\n", to_string(p->reason), to_string(r.status),
                   r.message.c_str());
    }
  }
  void map(const lcm::ReceiveBuffer*, const std::string& channel, const occupancy_grid_t* m) {
    if (!stamp_ok(channel, m->utime, "map")) return;
    std::string error;
    if (!grid_from_msg(*m, &grid, &error)) {
      std::cerr << "motion_planner: ignoring a bad map on " << channel << ": " << error << "\n";
      return;
    }
    publish(planner->on_map(grid));
  }
  void pose(const lcm::ReceiveBuffer*, const std::string& channel, const pose_xyt_t* m) {
    const TimedPose p = timed_pose_from_msg(*m);
    if (!std::isfinite(p.pose.x) || !std::isfinite(p.pose.y) || !std::isfinite(p.pose.theta)) {
      std::cerr << "motion_planner: ignoring a non-finite pose on " << channel << "\n";
      return;
    }
    if (!stamp_ok(channel, m->utime, "pose")) return;
    publish(planner->on_pose(p.pose));
  }
  void goal(const lcm::ReceiveBuffer*, const std::string& channel, const pose_xyt_t* m) {
    const TimedPose p = timed_pose_from_msg(*m);
    if (!std::isfinite(p.pose.x) || !std::isfinite(p.pose.y) || !std::isfinite(p.pose.theta)) {
      std::cerr << "motion_planner: ignoring a non-finite goal on " << channel << "\n";
      return;
    }
    if (!opt->quiet)
      std::fprintf(stderr, "motion_planner: goal (%.3f, %.3f, %.3f)\n", p.pose.x, p.pose.y, p.pose.theta);
    publish(planner->set_goal(p.pose));
  }
};

}  // namespace

int run_motion_planner_live(const std::string& lcm_url, const MotionPlannerRunOptions& opt,
                            const MotionPlannerParams& params) {
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    std::cerr << "motion_planner: cannot open LCM at " << lcm_url << "\n";
    return 1;
  }
  MotionPlanner planner(params);
  Handler h{&lcm, &opt, &planner, {}, 0, ChannelClocks()};
  if (opt.goal) planner.set_goal(*opt.goal);
  const ChannelNames& ch = opt.channels;
  // CheckedSubscriber: a message that does not decode is skipped, not thrown out of handle().
  CheckedSubscriber sub(lcm);
  sub.subscribe<occupancy_grid_t>(ch.slam_map, [&h](const occupancy_grid_t& m, const std::string& c) { h.map(nullptr, c, &m); });
  sub.subscribe<pose_xyt_t>(ch.slam_pose, [&h](const pose_xyt_t& m, const std::string& c) { h.pose(nullptr, c, &m); });
  sub.subscribe<pose_xyt_t>(ch.goal, [&h](const pose_xyt_t& m, const std::string& c) { h.goal(nullptr, c, &m); });
  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!opt.quiet)
    std::cerr << "motion_planner: on " << lcm_url << " (" << ch.slam_map << " + " << ch.slam_pose << " + " << ch.goal
              << " -> " << ch.controller_path << "); Ctrl-C to stop\n";
  const double t0 = monotonic_seconds();
  while (!g_stop) {
    if (lcm.handleTimeout(100) < 0) {
      if (g_stop) break;  // a signal interrupted the wait: a clean stop, not a failure
      std::cerr << "motion_planner: LCM receive failed\n";
      return 1;
    }
    if (opt.once && h.published > 0) return 0;
    if (opt.timeout_s > 0.0 && monotonic_seconds() - t0 > opt.timeout_s) {
      if (!opt.quiet) std::cerr << "motion_planner: timeout after " << opt.timeout_s << " s\n";
      return opt.once ? 2 : 0;
    }
  }
  return 0;
}

int publish_goal(const std::string& lcm_url, const ChannelNames& channels, const Pose2D& goal) {
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    std::cerr << "motion_planner: cannot open LCM at " << lcm_url << "\n";
    return 1;
  }
  const pose_xyt_t msg = pose_to_msg({utime_now(), goal});
  return lcm.publish(channels.goal, &msg) == 0 ? 0 : 1;
}

}  // namespace botlab
