#pragma once
// Shared by the rplidar_driver tests and the latency benchmark: the revolutions a log holds (as the
// emulator replays them), an LCM collector of what the driver publishes, and matching one to the other.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/lidar_t.hpp>

#include "common/lcm_log.hpp"
#include "common/lcm_subscribe.hpp"
#include "rplidar_emulator.hpp"
#include "test_process.hpp"

namespace rplidar_test {

// The real Mbot log when ../shared has it, else the shipped simulator log.
inline std::string source_log() {
  const std::string real = botlab_test::shared_path("botlab/logs/sweep_drive_square_10mx10m_5cm.log");
  if (botlab_test::file_exists(real)) return real;
  return std::string(BOTLAB_DATA_DIR) + "/drive_square_10mx10m_5cm.log";
}

// One scan as the device would measure it: beams in clockwise order from 0 degrees.
inline rplidar_emu::EmuRevolution revolution_of(const lidar_t& m, double period_s) {
  rplidar_emu::EmuRevolution r;
  r.period_s = period_s;
  for (int i = 0; i < m.num_ranges; ++i) {
    double a = std::fmod(m.thetas[i] * 180.0 / M_PI, 360.0);
    if (a < 0) a += 360.0;
    if (a >= 360.0 - 1.0 / 128) a = 0.0;  // rounds to 360 degrees in q6: the same direction as 0
    const double range = std::isfinite(m.ranges[i]) && m.ranges[i] > 0 && m.ranges[i] < 16.0 ? m.ranges[i] : 0.0;
    r.beams.push_back({a, 1000.0 * range});
  }
  std::stable_sort(r.beams.begin(), r.beams.end(),
                   [](const rplidar_emu::EmuBeam& x, const rplidar_emu::EmuBeam& y) { return x.angle_deg < y.angle_deg; });
  return r;
}

// The first `count` LIDAR scans of a log (count < 0: all), with their utimes.
struct LogScans {
  std::vector<lidar_t> scans;
  std::vector<int64_t> utimes;
};
inline LogScans read_scans(const std::string& log, int count, const std::string& channel = "LIDAR") {
  LogScans out;
  botlab::LogReader reader(log);
  reader.on<lidar_t>(channel, [&](const lidar_t& m, int64_t) {
    if (count < 0 || static_cast<int>(out.scans.size()) < count) {
      out.scans.push_back(m);
      out.utimes.push_back(m.utime);
    }
  });
  reader.run([&] { return count < 0 || static_cast<int>(out.scans.size()) < count; });
  return out;
}

struct Received {
  lidar_t msg;
  std::chrono::steady_clock::time_point at;
};

// Collects lidar_t from one channel on its own thread.
class LidarCollector {
 public:
  LidarCollector(const std::string& url, const std::string& channel) : lcm_(url), sub_(lcm_) {
    sub_.subscribe<lidar_t>(channel, [this](const lidar_t& m, const std::string&) { on_msg(m); });
    thread_ = std::thread([this] {
      while (!stop_) lcm_.handleTimeout(20);
    });
  }
  ~LidarCollector() {
    stop_ = true;
    thread_.join();
  }
  bool good() { return lcm_.good(); }
  std::size_t count() {
    std::lock_guard<std::mutex> l(mu_);
    return got_.size();
  }
  std::vector<Received> all() {
    std::lock_guard<std::mutex> l(mu_);
    return got_;
  }
  // Waits until at least n messages have come (or the timeout).
  bool wait_for(std::size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> l(mu_);
    return cv_.wait_for(l, timeout, [&] { return got_.size() >= n; });
  }

 private:
  void on_msg(const lidar_t& m) {
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> l(mu_);
    got_.push_back({m, now});
    cv_.notify_all();
  }
  lcm::LCM lcm_;
  botlab::CheckedSubscriber sub_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<Received> got_;
};

// Tolerances of the protocol's quantisation: standard SCAN angles in 1/64 degree and distances in
// 1/4 mm; EXPRESS_SCAN angle offsets in 1/8 degree and distances in whole mm.
struct Tolerance {
  double angle_deg, range_mm;
};
inline Tolerance standard_tolerance() { return {1.0 / 64, 0.25}; }
inline Tolerance express_tolerance() { return {1.0 / 8, 0.5}; }

// Whether a published message carries exactly this revolution's beams (count, angles, ranges).
inline bool matches(const lidar_t& m, const rplidar_emu::EmuRevolution& r, const Tolerance& tol,
                    std::string* why = nullptr) {
  if (m.num_ranges != static_cast<int>(r.beams.size())) {
    if (why) *why = std::to_string(m.num_ranges) + " beams, want " + std::to_string(r.beams.size());
    return false;
  }
  for (int i = 0; i < m.num_ranges; ++i) {
    const double a = m.thetas[i] * 180.0 / M_PI;
    double da = std::remainder(a - r.beams[i].angle_deg, 360.0);
    const double dr = std::fabs(1000.0 * m.ranges[i] - r.beams[i].range_mm);
    if (std::fabs(da) > tol.angle_deg + 1e-6 || dr > tol.range_mm + 1e-3) {
      if (why)
        *why = "beam " + std::to_string(i) + ": angle " + std::to_string(a) + " vs " +
               std::to_string(r.beams[i].angle_deg) + ", range " + std::to_string(1000.0 * m.ranges[i]) + " vs " +
               std::to_string(r.beams[i].range_mm) + " mm";
      return false;
    }
  }
  return true;
}

// Which of the revolutions a message is, or -1.
inline int match_index(const lidar_t& m, const std::vector<rplidar_emu::EmuRevolution>& revs, const Tolerance& tol) {
  for (std::size_t k = 0; k < revs.size(); ++k)
    if (matches(m, revs[k], tol)) return static_cast<int>(k);
  return -1;
}

// Polls a condition every 10 ms up to a timeout.
inline bool wait_until(const std::function<bool()>& cond, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!cond()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

inline std::string read_text(const std::string& path) {
  std::string s;
  if (std::FILE* f = std::fopen(path.c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
    std::fclose(f);
  }
  return s;
}

inline int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace rplidar_test
