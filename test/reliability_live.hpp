#pragma once
// Harness of the live hostile-message tests (test/reliability_live_*.cpp): a shipped simulator log held
// in memory and published on a ttl=0 LCM URL at a chosen speed, with a hook that may alter, drop or add
// messages on the way; a receiver that records what the process under test publishes; and the log's
// TRUE_POSE, to score the poses received against.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_decode.hpp"
#include "common/lcm_log.hpp"
#include "common/pose_buffer.hpp"

namespace botlab_test {

struct LogEvent {
  std::string channel;
  std::vector<uint8_t> data;
  int64_t utime = 0;  // the log's event time
};

template <class Msg>
std::vector<uint8_t> encode_msg(const Msg& m) {
  std::vector<uint8_t> b(m.getEncodedSize());
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

template <class Msg>
bool decode_event(const LogEvent& e, Msg* m) {
  return botlab::decode_message(e.data.data(), static_cast<int>(e.data.size()), m);
}

// The events of `channels` in the first `max_seconds` of the log (all when <= 0).
inline std::vector<LogEvent> load_events(const std::string& path, const std::vector<std::string>& channels,
                                         double max_seconds = 0.0) {
  std::vector<LogEvent> out;
  botlab::LogReader r(path);
  r.set_warning_sink([](const std::string&) {});
  int64_t first = -1;
  r.on_any([&](const std::string& ch, const void* data, int len, int64_t t) {
    if (first < 0) first = t;
    if (max_seconds > 0.0 && static_cast<double>(t - first) > 1e6 * max_seconds) return;
    for (const std::string& c : channels)
      if (c == ch) {
        const auto* p = static_cast<const uint8_t*>(data);
        out.push_back({ch, std::vector<uint8_t>(p, p + len), t});
      }
  });
  r.run();
  return out;
}

// The log's TRUE_POSE as a buffer, to interpolate the truth at any time of the log.
inline botlab::PoseBuffer truth_of(const std::vector<LogEvent>& events) {
  botlab::PoseBufferParams bp;
  bp.capacity = 1'000'000;
  bp.max_extrapolation_us = 50'000;
  botlab::PoseBuffer truth(bp);
  for (const LogEvent& e : events) {
    pose_xyt_t m;
    if (e.channel == "TRUE_POSE" && decode_event(e, &m)) truth.add(botlab::timed_pose_from_msg(m));
  }
  return truth;
}

// Publishes the events in order, paced at `speed` times the log's rate. `hook` sees each event before it
// is sent and may change it, or send others through `send` (return false to drop the event itself).
using SendFn = std::function<void(const std::string& channel, const std::vector<uint8_t>& data)>;
using HookFn = std::function<bool(LogEvent& e, const SendFn& send)>;
inline void play(lcm::LCM& lcm, std::vector<LogEvent> events, double speed, const HookFn& hook = {}) {
  if (events.empty()) return;
  const SendFn send = [&lcm](const std::string& ch, const std::vector<uint8_t>& d) {
    lcm.publish(ch, d.data(), static_cast<unsigned int>(d.size()));
  };
  const auto wall0 = std::chrono::steady_clock::now();
  const int64_t t0 = events.front().utime;
  for (LogEvent& e : events) {
    const auto due = wall0 + std::chrono::microseconds(static_cast<int64_t>(static_cast<double>(e.utime - t0) / speed));
    std::this_thread::sleep_until(due);
    if (hook && !hook(e, send)) continue;
    send(e.channel, e.data);
  }
}

// What a process published on one pose channel, with when it arrived.
struct ReceivedPoses {
  std::mutex mu;
  std::vector<botlab::TimedPose> poses;
  std::vector<std::chrono::steady_clock::time_point> arrivals;
  void add(const pose_xyt_t& m) {
    std::lock_guard<std::mutex> lock(mu);
    poses.push_back(botlab::timed_pose_from_msg(m));
    arrivals.push_back(std::chrono::steady_clock::now());
  }
  std::vector<botlab::TimedPose> copy() {
    std::lock_guard<std::mutex> lock(mu);
    return poses;
  }
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mu);
    return poses.size();
  }
};

// Runs lcm.handleTimeout on a thread until destroyed.
class Receiver {
 public:
  explicit Receiver(lcm::LCM& lcm) : lcm_(lcm), thread_([this] {
    while (!stop_) lcm_.handleTimeout(50);
  }) {}
  ~Receiver() {
    stop_ = true;
    thread_.join();
  }

 private:
  lcm::LCM& lcm_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Waits until pred() holds or the timeout passes; returns pred().
inline bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return pred();
}

struct PoseErrors {
  int count = 0;
  double mean_m = 0.0, max_m = 0.0;
};
// Errors of the poses stamped in [from, to) against the truth at `offset_us` after their stamp (SLAM_POSE
// carries its scan's utime and holds for the scan's end), skipping stamps the truth does not cover.
inline PoseErrors pose_errors(const std::vector<botlab::TimedPose>& poses, const botlab::PoseBuffer& truth,
                              int64_t from, int64_t to, int64_t offset_us) {
  PoseErrors e;
  double sum = 0.0;
  for (const botlab::TimedPose& p : poses) {
    if (p.utime < from || p.utime >= to) continue;
    const auto t = truth.at(p.utime + offset_us);
    if (!t) continue;
    const double d = botlab::distance(*t, p.pose);
    sum += d;
    e.max_m = std::max(e.max_m, d);
    ++e.count;
  }
  e.mean_m = e.count > 0 ? sum / e.count : 0.0;
  return e;
}

}  // namespace botlab_test
