#include "sim/lcm_sim.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>

#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/mbot_encoder_t.hpp>
#include <lcmtypes/mbot_motor_command_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/timestamp_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "common/lcm_subscribe.hpp"
#include "common/time_utils.hpp"

namespace botlab {
namespace {

template <class Msg>
std::vector<uint8_t> encode(const Msg& m) {
  std::vector<uint8_t> buf(m.getEncodedSize());
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

struct Keyed {
  int64_t utime;
  int priority;
  SimEvent event;
};

mbot_encoder_t encoder_msg(const EncoderReading& r) {
  mbot_encoder_t m;
  m.utime = r.utime;
  m.leftticks = r.left_ticks;
  m.rightticks = r.right_ticks;
  m.left_delta = static_cast<int16_t>(std::clamp(r.left_delta, -32768, 32767));
  m.right_delta = static_cast<int16_t>(std::clamp(r.right_delta, -32768, 32767));
  return m;
}

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

}  // namespace

std::vector<SimEvent> encode_outputs(const SimOutputs& out, const ChannelNames& ch, const EventOptions& opt) {
  std::vector<Keyed> k;
  k.reserve(out.scans.size() * 2 + out.odometry.size() * 2 + out.true_poses.size() + out.timesyncs.size());
  for (const SimScan& s : out.scans) {
    k.push_back({s.scan.utime, 0, {s.scan.utime, &ch.lidar, encode(scan_to_msg(s.scan))}});
    if (opt.slam_pose) k.push_back({s.scan.utime, 1, {s.scan.utime, &ch.slam_pose, encode(pose_to_msg(s.true_end))}});
  }
  for (const TimedPose& p : out.odometry) k.push_back({p.utime, 2, {p.utime, &ch.odometry, encode(odometry_to_msg(p))}});
  for (const EncoderReading& r : out.encoders) k.push_back({r.utime, 3, {r.utime, &ch.encoders, encode(encoder_msg(r))}});
  for (const TimedPose& p : out.true_poses) k.push_back({p.utime, 4, {p.utime, &ch.true_pose, encode(pose_to_msg(p))}});
  for (int64_t t : out.timesyncs) {
    timestamp_t m;
    m.utime = t;
    k.push_back({t, 5, {t, &ch.timesync, encode(m)}});
  }
  std::stable_sort(k.begin(), k.end(), [](const Keyed& a, const Keyed& b) {
    return a.utime != b.utime ? a.utime < b.utime : a.priority < b.priority;
  });
  std::vector<SimEvent> events;
  events.reserve(k.size());
  for (Keyed& e : k) events.push_back(std::move(e.event));
  return events;
}

ScriptedResult run_scripted(const World& world, const Route& route, const SimParams& params,
                            const ScriptedOptions& opt) {
  ScriptedResult res;
  MbotSim sim(world, params);
  RouteDriver driver(route);
  // Renamed into place by close(): a run that throws leaves no half log under the output's name.
  LogWriter log(opt.out_path, LogWriteMode::kAtomic);
  const int64_t control_us = std::max<int64_t>(1, std::llround(1e6 / opt.control_rate_hz));
  const int64_t tail_us = std::llround(opt.tail_s * 1e6);
  const int64_t max_us = std::llround(opt.max_sim_s * 1e6);
  const Pose2D start = params.start_pose;
  int64_t done_at = -1;
  auto write_outputs = [&]() {
    const SimOutputs out = sim.take_outputs();
    res.scans += static_cast<int>(out.scans.size());
    for (const SimEvent& e : encode_outputs(out, opt.channels, opt.events))
      log.write_raw(*e.channel, e.utime, e.data.data(), static_cast<int>(e.data.size()));
    if (!out.odometry.empty()) {
      res.final_odometry = out.odometry.back();
      // Odometry starts at (0,0,0) in its own frame: compare with the truth seen from the start pose.
      const Pose2D t = relative(start, sim.true_pose());
      res.max_odometry_error_m = std::max(res.max_odometry_error_m, distance(t, res.final_odometry.pose));
    }
    return out.collisions;
  };
  write_outputs();
  while (true) {
    const int64_t now = sim.utime();
    DriveCommand c{};
    if (done_at < 0) {
      c = driver.update(now, sim.true_pose());
      if (c.failed) {
        res.message = c.message;
        break;
      }
      if (c.done) done_at = now;
    }
    if (done_at >= 0 && now - done_at >= tail_us) {
      res.ok = true;
      break;
    }
    if (now - params.start_utime > max_us) {
      res.message = route.name + ": the route did not finish within " + std::to_string(opt.max_sim_s) + " s";
      break;
    }
    sim.set_command(c.v, c.w);
    if (opt.log_commands) {
      mbot_motor_command_t m;
      m.utime = now;
      m.trans_v = static_cast<float>(c.v);
      m.angular_v = static_cast<float>(c.w);
      log.write(opt.channels.motor_command, now, m);
    }
    sim.step_us(control_us);
    const std::vector<SimCollision> hits = write_outputs();
    if (!hits.empty()) {
      const RouteStep* s = driver.current();
      char buf[256];
      std::snprintf(buf, sizeof buf, "the robot hit a wall at (%.2f, %.2f) heading %.0f deg, %.2f s into the route",
                    hits.front().pose.x, hits.front().pose.y, hits.front().pose.theta * 180.0 / M_PI,
                    (hits.front().utime - params.start_utime) * 1e-6);
      res.message = s ? route.name + ":" + std::to_string(s->line) + ": '" + s->text + "': " + buf : route.name + ": " + buf;
      break;
    }
  }
  res.sim_seconds = (sim.utime() - params.start_utime) * 1e-6;
  res.collisions = sim.collision_count();
  res.distance_m = sim.distance_driven();
  res.final_true = {sim.utime(), sim.true_pose()};
  log.close();
  return res;
}

int run_live(const World& world, const SimParams& params, const LiveOptions& opt) {
  lcm::LCM lcm(opt.lcm_url);
  if (!lcm.good()) {
    std::fprintf(stderr, "mbot_sim: cannot open LCM at %s\n", opt.lcm_url.c_str());
    return 1;
  }
  MbotSim sim(world, params);
  bool have_cmd = false;
  double cmd_v = 0, cmd_w = 0;
  CheckedSubscriber sub(lcm);  // decodes defensively: a malformed message is skipped, not fatal
  sub.subscribe<mbot_motor_command_t>(opt.channels.motor_command, [&](const mbot_motor_command_t& m, const std::string&) {
    if (!std::isfinite(m.trans_v) || !std::isfinite(m.angular_v)) return;  // a bad command is ignored
    have_cmd = true;
    cmd_v = m.trans_v;
    cmd_w = m.angular_v;
  });
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (opt.verbose)
    std::fprintf(stderr, "mbot_sim: live on %s at %.1fx real time, listening on %s\n", opt.lcm_url.c_str(), opt.speed,
                 opt.channels.motor_command.c_str());
  const double start_wall = monotonic_seconds();
  const int64_t duration_us = std::llround(opt.duration_s * 1e6);
  int64_t sim_elapsed_us = 0;
  while (!g_stop) {
    // Where simulated time should be now; step to it, then publish what it produced.
    const double wall = monotonic_seconds() - start_wall;
    int64_t target = std::llround(wall * opt.speed * 1e6);
    if (duration_us > 0) target = std::min(target, duration_us);
    if (target > sim_elapsed_us) {
      sim.step_us(target - sim_elapsed_us);
      sim_elapsed_us = target;
      const SimOutputs out = sim.take_outputs();
      for (const SimCollision& c : out.collisions)
        std::fprintf(stderr, "mbot_sim: collision at (%.2f, %.2f), t = %.2f s\n", c.pose.x, c.pose.y,
                     (c.utime - params.start_utime) * 1e-6);
      for (const SimEvent& e : encode_outputs(out, opt.channels, opt.events))
        lcm.publish(*e.channel, e.data.data(), static_cast<unsigned>(e.data.size()));
    }
    if (duration_us > 0 && sim_elapsed_us >= duration_us) break;
    // Wait for commands until the next tick.
    const double next = (std::floor((monotonic_seconds() - start_wall) / opt.tick_s) + 1) * opt.tick_s;
    int wait_ms = static_cast<int>(std::ceil((next - (monotonic_seconds() - start_wall)) * 1000.0));
    while (wait_ms > 0 && !g_stop) {
      const double t0 = monotonic_seconds();
      if (lcm.handleTimeout(wait_ms) < 0) break;
      wait_ms -= static_cast<int>(std::ceil((monotonic_seconds() - t0) * 1000.0));
    }
    if (have_cmd) {
      sim.set_command(cmd_v, cmd_w);
      have_cmd = false;
    }
  }
  if (opt.verbose)
    std::fprintf(stderr, "mbot_sim: stopped after %.1f simulated s, %d collisions, %.2f m driven\n",
                 sim_elapsed_us * 1e-6, sim.collision_count(), sim.distance_driven());
  return 0;
}

}  // namespace botlab
