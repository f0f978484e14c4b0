#include "mbot/lcm_motion_controller.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>

#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/mbot_motor_command_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/robot_path_t.hpp>
#include <lcmtypes/timestamp_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_subscribe.hpp"
#include "common/stream_clock.hpp"
#include "common/time_utils.hpp"
#include "mbot/clock_sync.hpp"

namespace botlab {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_controller_signal(int) { g_stop = true; }

int64_t local_utime() { return seconds_to_utime(monotonic_seconds()); }

// Each stream's stamps are checked where they enter (common/stream_clock.hpp): an outlier neither
// reaches the controller nor moves the clock estimate (one stamp from the far future would make every
// real pose look stale, or a future pose look fresh forever); a restarted stream restarts the clock.
struct StampFilter {
  explicit StampFilter(const char* n) : name(n) {}
  const char* name;
  StreamClock clock;
  int64_t outliers = 0;
  // True when the message is to be used; *restarted when its stream just restarted.
  bool accept(int64_t utime, int64_t local, bool* restarted) {
    const StampVerdict v = clock.check(utime, local);
    *restarted = v == StampVerdict::kRestart;
    if (v != StampVerdict::kOutlier) return true;
    if (outliers++ == 0)
      std::fprintf(stderr, "motion_controller: a %s message stamped %lld is far from the stream's recent stamps: ignored "
                           "(further ones are counted)\n", name, static_cast<long long>(utime));
    return false;
  }
};

struct Handler {
  MotionController* controller;
  ClockSync* clock;
  bool verbose;
  int paths = 0, poses = 0;
  StampFilter pose_stamps{"pose"}, odometry_stamps{"odometry"}, timesync_stamps{"timesync"};
  int restarts = 0;

  // A stamp of any of the clock's streams; false for an outlier.
  bool observe(StampFilter* f, int64_t utime) {
    const int64_t local = local_utime();
    bool restarted = false;
    if (!f->accept(utime, local, &restarted)) return false;
    if (restarted) {
      // The sender's clock jumped: the estimate starts again from this message, the controller's pose too.
      *clock = ClockSync();
      controller->restart_clock();
      ++restarts;
      std::fprintf(stderr, "motion_controller: the %s stream restarted at utime %lld: following it\n", f->name,
                   static_cast<long long>(utime));
    }
    clock->observe(utime, local);
    return true;
  }

  void path(const lcm::ReceiveBuffer*, const std::string&, const robot_path_t* m) {
    std::vector<Pose2D> path;
    const int n = std::min<int>(m->path_length, static_cast<int>(m->path.size()));
    for (int i = 0; i < n; ++i) {
      const pose_xyt_t& q = m->path[i];
      if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.theta)) {
        std::fprintf(stderr, "motion_controller: path pose %d is not finite: path ignored, stopping\n", i);
        controller->clear_path();
        return;
      }
      path.push_back({q.x, q.y, wrap_angle(q.theta)});
    }
    // botlab: a path of length 1 means "no path found": stop.
    if (path.size() <= 1) path.clear();
    controller->set_path(path);
    ++paths;
    if (verbose) std::fprintf(stderr, "motion_controller: new path of %zu poses\n", path.size());
  }
  void pose(const lcm::ReceiveBuffer*, const std::string&, const pose_xyt_t* m) {
    if (!std::isfinite(m->x) || !std::isfinite(m->y) || !std::isfinite(m->theta)) return;
    if (!observe(&pose_stamps, m->utime)) return;
    controller->set_pose(timed_pose_from_msg(*m));
    ++poses;
  }
  void odometry(const lcm::ReceiveBuffer*, const std::string&, const odometry_t* m) {
    observe(&odometry_stamps, m->utime);
  }
  void timesync(const lcm::ReceiveBuffer*, const std::string&, const timestamp_t* m) {
    observe(&timesync_stamps, m->utime);
  }
};

}  // namespace

int run_motion_controller(const MotionControllerRunOptions& opt) {
  lcm::LCM lcm(opt.lcm_url);
  if (!lcm.good()) {
    std::fprintf(stderr, "motion_controller: cannot open LCM at %s\n", opt.lcm_url.c_str());
    return 1;
  }
  if (!(opt.rate_hz > 0.0 && opt.rate_hz <= 1000.0)) {
    std::fprintf(stderr, "motion_controller: --rate-hz must be in (0, 1000], got %g\n", opt.rate_hz);
    return 2;
  }
  MotionController controller(opt.params);
  ClockSync clock;
  Handler h{&controller, &clock, opt.verbose};
  const std::string pose_channel = opt.pose_channel.empty() ? opt.channels.slam_pose : opt.pose_channel;
  // CheckedSubscriber: a message that does not decode is skipped, not thrown out of handle().
  CheckedSubscriber sub(lcm);
  sub.subscribe<robot_path_t>(opt.channels.controller_path,
                              [&h](const robot_path_t& m, const std::string& c) { h.path(nullptr, c, &m); });
  sub.subscribe<pose_xyt_t>(pose_channel, [&h](const pose_xyt_t& m, const std::string& c) { h.pose(nullptr, c, &m); });
  if (opt.clock == ControllerClock::kSync) {
    sub.subscribe<odometry_t>(opt.channels.odometry,
                              [&h](const odometry_t& m, const std::string& c) { h.odometry(nullptr, c, &m); });
    sub.subscribe<timestamp_t>(opt.channels.timesync,
                               [&h](const timestamp_t& m, const std::string& c) { h.timesync(nullptr, c, &m); });
  }
  std::signal(SIGINT, on_controller_signal);
  std::signal(SIGTERM, on_controller_signal);
  if (!opt.quiet)
    std::fprintf(stderr, "motion_controller: %s on %s, poses from %s, commands on %s at %.0f Hz\n",
                 opt.channels.controller_path.c_str(), opt.lcm_url.c_str(), pose_channel.c_str(),
                 opt.channels.motor_command.c_str(), opt.rate_hz);

  const double period = 1.0 / opt.rate_hz;
  const double start = monotonic_seconds();
  double next = start;
  ControllerMode last_mode = ControllerMode::kIdle;
  auto now_utime = [&]() {
    if (opt.clock == ControllerClock::kWall) return utime_now();
    return clock.valid() ? clock.now(local_utime()) : int64_t{0};
  };
  auto publish = [&](double v, double w, int64_t utime) {
    mbot_motor_command_t cmd;
    cmd.utime = utime;
    cmd.trans_v = static_cast<float>(v);
    cmd.angular_v = static_cast<float>(w);
    lcm.publish(opt.channels.motor_command, &cmd);
  };
  while (!g_stop) {
    if (opt.duration_s > 0.0 && monotonic_seconds() - start >= opt.duration_s) break;
    next += period;
    for (;;) {
      const int wait_ms = static_cast<int>(std::ceil((next - monotonic_seconds()) * 1000.0));
      if (wait_ms <= 0 || g_stop) break;
      if (lcm.handleTimeout(wait_ms) < 0) break;
    }
    if (monotonic_seconds() - next > 5 * period) next = monotonic_seconds();  // fell behind: do not burst
    const int64_t now = now_utime();
    const ControllerOutput out = controller.step(now);
    publish(out.v, out.w, now);
    if (opt.verbose && out.mode != last_mode) {
      std::fprintf(stderr, "motion_controller: %s (%.2f m to go)\n", to_string(out.mode), out.distance_to_goal_m);
    }
    last_mode = out.mode;
  }
  // Leave the robot stopped.
  for (int i = 0; i < 3; ++i) publish(0.0, 0.0, now_utime());
  if (!opt.quiet)
    std::fprintf(stderr,
                 "motion_controller: stopped (%d paths, %d poses received; stamp outliers ignored: %lld poses, %lld "
                 "odometry, %lld timesync; %d stream restarts)\n",
                 h.paths, h.poses, static_cast<long long>(h.pose_stamps.outliers),
                 static_cast<long long>(h.odometry_stamps.outliers), static_cast<long long>(h.timesync_stamps.outliers),
                 h.restarts);
  return 0;
}

}  // namespace botlab
