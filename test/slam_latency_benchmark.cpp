// Live per-scan latency of slam_main: from a LIDAR message being published to the SLAM_POSE it causes
// being received, with slam_main a child process on the LCM URL and a shipped log republished in its own
// time order at real time (or --speed times it). SlamSystem stamps each SLAM_POSE with the utime of the
// scan it was computed for (slam_system.cpp, process_scan), so every pose is matched to its scan by that
// utime exactly. Scans slam_main dropped (busy) or had not processed by the end have no pose: sent minus
// received. The baseline is LCM alone (a lidar_t of the same size published and received by this process),
// measured in the same run.
//
//   slam_latency_benchmark [--log FILE] [--seconds S] [--speed X] [--url URL] [--lag-ms MS] [--dump FILE.csv]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/channels.hpp"
#include "common/lcm_log.hpp"
#include "common/lcm_subscribe.hpp"
#include "common/lcm_url.hpp"
#include "latency_quantile.hpp"
#include "test_process.hpp"

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

const botlab::ChannelNames kChannels;
const std::string kBaselineChannel = "SLAM_LATENCY_BASELINE";

struct Event {
  std::string channel;
  std::vector<uint8_t> data;
  int64_t log_utime = 0;
  int64_t lidar_utime = -1;  // LIDAR: the message's utime (what its SLAM_POSE will carry)
};

// The log's events up to `seconds` after its first (0: all), without slam_main's own output channels
// (the shipped logs hold a recorded SLAM_POSE, which would collide with the one measured).
std::vector<Event> read_events(const std::string& path, double seconds, double lag_ms, lidar_t* sample) {
  std::vector<Event> out;
  botlab::LogReader reader(path);
  int64_t first = -1;
  bool have_sample = false;
  reader.on_any([&](const std::string& ch, const void* data, int len, int64_t t) {
    if (first < 0) first = t;
    if (seconds > 0 && static_cast<double>(t - first) > 1e6 * seconds) return;
    if (ch == kChannels.slam_pose || ch == kChannels.slam_map || ch == kChannels.slam_particles) return;
    Event e{ch, std::vector<uint8_t>(static_cast<const uint8_t*>(data), static_cast<const uint8_t*>(data) + len), t, -1};
    if (ch == kChannels.lidar) {
      lidar_t m;
      if (!botlab::decode_message(data, len, &m)) return;
      e.lidar_utime = m.utime;
      if (!have_sample) *sample = m, have_sample = true;
    }
    out.push_back(std::move(e));
  });
  reader.run();
  if (lag_ms != 0.0) {
    // Every event but the scans moved in time (the moved times only pace the replay; stamps are kept).
    const auto lag = static_cast<int64_t>(std::llround(1e3 * lag_ms));
    for (Event& e : out)
      if (e.lidar_utime < 0) e.log_utime += lag;
    std::stable_sort(out.begin(), out.end(), [](const Event& a, const Event& b) { return a.log_utime < b.log_utime; });
  }
  return out;
}

// SLAM_POSE (and the baseline's lidar_t) received on this process's own thread, stamped on arrival;
// SLAM_MAP only counted (raw, not decoded).
class Receiver {
 public:
  explicit Receiver(const std::string& url) : lcm_(url), sub_(lcm_) {
    sub_.subscribe<pose_xyt_t>(kChannels.slam_pose, [this](const pose_xyt_t& m, const std::string&) {
      const auto now = Clock::now();
      std::lock_guard<std::mutex> l(mu_);
      if (open_) poses_.push_back({m.utime, now});
      cv_.notify_all();
    });
    sub_.subscribe<lidar_t>(kBaselineChannel, [this](const lidar_t&, const std::string&) {
      const auto now = Clock::now();
      std::lock_guard<std::mutex> l(mu_);
      baseline_.push_back(now);
      cv_.notify_all();
    });
    map_sub_ = lcm_.subscribeFunction(kChannels.slam_map, &Receiver::on_map, this);
    thread_ = std::thread([this] {
      while (!stop_) lcm_.handleTimeout(20);
    });
  }
  ~Receiver() {
    stop_ = true;
    thread_.join();
    lcm_.unsubscribe(map_sub_);
  }
  bool good() { return lcm_.good(); }

  struct Pose {
    int64_t utime;
    Clock::time_point at;
  };
  // Starts a new measurement: poses from now on are kept until close().
  void open() {
    std::lock_guard<std::mutex> l(mu_);
    poses_.clear();
    maps_ = 0;
    map_bytes_ = 0;
    open_ = true;
  }
  // Ends it: later poses (slam_main's flush at SIGTERM) are not live and not kept.
  std::vector<Pose> close() {
    std::lock_guard<std::mutex> l(mu_);
    open_ = false;
    return poses_;
  }
  std::size_t pose_count() {
    std::lock_guard<std::mutex> l(mu_);
    return poses_.size();
  }
  bool wait_poses(std::size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> l(mu_);
    return cv_.wait_for(l, timeout, [&] { return poses_.size() >= n; });
  }
  // The arrival time of the n-th baseline message (1-based), or nothing on timeout.
  bool wait_baseline(std::size_t n, std::chrono::milliseconds timeout, Clock::time_point* at) {
    std::unique_lock<std::mutex> l(mu_);
    if (!cv_.wait_for(l, timeout, [&] { return baseline_.size() >= n; })) return false;
    *at = baseline_[n - 1];
    return true;
  }
  int64_t maps() {
    std::lock_guard<std::mutex> l(mu_);
    return maps_;
  }
  int64_t map_bytes() {
    std::lock_guard<std::mutex> l(mu_);
    return map_bytes_;
  }

 private:
  static void on_map(const lcm::ReceiveBuffer* rbuf, const std::string&, Receiver* self) {
    std::lock_guard<std::mutex> l(self->mu_);
    if (!self->open_) return;
    ++self->maps_;
    self->map_bytes_ += rbuf->data_size;
  }
  lcm::LCM lcm_;
  botlab::CheckedSubscriber sub_;
  lcm::Subscription* map_sub_ = nullptr;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool open_ = false;
  std::vector<Pose> poses_;
  std::vector<Clock::time_point> baseline_;
  int64_t maps_ = 0, map_bytes_ = 0;
};

struct Row {
  std::string what;
  std::size_t sent = 0, received = 0, unmatched = 0;
  std::vector<double> ms;
  std::vector<int64_t> utimes;    // the scan of each entry of ms
  double slam_ms_per_scan = NAN;  // slam_main's own figure (time inside SlamSystem), from its last line
  int64_t maps = -1, map_bytes = 0;
};

// slam_main's "stopped after N scans (X ms/scan)" line.
double slam_ms_per_scan(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const std::size_t at = s.rfind("scans (");
  return at == std::string::npos ? NAN : std::atof(s.c_str() + at + 7);
}

Row baseline(Receiver& rx, lcm::LCM& pub, const lidar_t& msg, int count) {
  Row row;
  row.what = "LCM alone (baseline)";
  // Spaced like a scan stream, so the receiver is idle at each publish as it is for slam_main's scans.
  constexpr auto kGap = 20ms;
  for (int i = 0; i < count; ++i) {
    const auto t0 = Clock::now();
    pub.publish(kBaselineChannel, &msg);
    ++row.sent;
    Clock::time_point at;
    if (!rx.wait_baseline(static_cast<std::size_t>(i + 1), 2s, &at)) break;
    ++row.received;
    row.ms.push_back(1e3 * std::chrono::duration<double>(at - t0).count());
    std::this_thread::sleep_for(kGap);
  }
  return row;
}

Row slam_latency(const std::string& what, const std::vector<std::string>& mode_args, const std::vector<Event>& events,
                 double speed, const std::string& url, const std::string& dir, Receiver& rx, lcm::LCM& pub) {
  Row row;
  row.what = what;
  std::vector<std::string> argv = {botlab_test::bin_path("slam_main"), "--lcm-url", url, "--no-progress"};
  argv.insert(argv.end(), mode_args.begin(), mode_args.end());
  std::string name = what;
  std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  const std::string out = dir + "/slam_main_" + name + ".txt";
  rx.open();
  botlab_test::ChildProcess slam(argv, {}, out);
  // The line slam_main prints once its subscriptions are made (lcm_slam_node.cpp).
  if (!botlab_test::wait_for_output(slam, out, "Ctrl-C to stop")) {
    std::fprintf(stderr, "%s: slam_main never subscribed (see %s)\n", what.c_str(), out.c_str());
    rx.close();
    return row;
  }
  std::map<int64_t, Clock::time_point> sent_at;  // scan utime -> when it was published
  const auto start = Clock::now();
  const int64_t first = events.empty() ? 0 : events.front().log_utime;
  for (const Event& e : events) {
    const auto due = start + std::chrono::microseconds(
                                 static_cast<int64_t>(static_cast<double>(e.log_utime - first) / speed));
    std::this_thread::sleep_until(due);
    if (e.lidar_utime >= 0) {
      sent_at[e.lidar_utime] = Clock::now();
      ++row.sent;
    }
    pub.publish(e.channel, e.data.data(), static_cast<unsigned int>(e.data.size()));
  }
  // The last scans' poses: at most a second of waiting (a scan can wait for the next one, or be dropped).
  rx.wait_poses(row.sent, 1000ms);
  const std::vector<Receiver::Pose> poses = rx.close();
  row.maps = rx.maps();
  row.map_bytes = rx.map_bytes();
  slam.stop();
  for (const Receiver::Pose& p : poses) {
    const auto it = sent_at.find(p.utime);
    if (it == sent_at.end()) {
      ++row.unmatched;
      continue;
    }
    ++row.received;
    row.ms.push_back(1e3 * std::chrono::duration<double>(p.at - it->second).count());
    row.utimes.push_back(p.utime);
  }
  row.slam_ms_per_scan = slam_ms_per_scan(out);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"slam_latency_benchmark: LIDAR published -> its SLAM_POSE received, slam_main live on LCM"};
  std::string log = std::string(BOTLAB_DATA_DIR) + "/drive_square_10mx10m_5cm.log";
  double seconds = 0.0, speed = 1.0, target_ms = 20.0;
  std::string url;
  int baseline_count = 200;
  double lag_ms = 0.0;
  std::string dump;
  app.add_option("--log", log, "LCM log to republish (LIDAR, ODOMETRY, TRUE_POSE, ...)")->capture_default_str()
      ->check(CLI::ExistingFile);
  app.add_option("--seconds", seconds, "only the log's first S seconds per mode (0: all)")->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--speed", speed, "replay at this multiple of real time (the stamps are unchanged)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--url", url, "LCM URL (default: $LCM_DEFAULT_URL, else " + std::string(botlab::kDefaultLcmUrl) + ")");
  app.add_option("--baseline-count", baseline_count, "messages in the LCM-alone baseline")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--target-ms", target_ms, "the p99 target the table is reported against")->capture_default_str();
  app.add_option("--lag-ms", lag_ms,
                 "diagnosis: publish every event but LIDAR this much later than its log time (negative: earlier). "
                 "The shipped logs hold each scan's end-time ODOMETRY right after the scan, at the same time")
      ->capture_default_str();
  app.add_option("--dump", dump, "write every scan's latency here (CSV: mode,scan_utime,ms)");
  CLI11_PARSE(app, argc, argv);
  url = botlab::resolve_lcm_url(url);
  const std::string dir = std::filesystem::temp_directory_path().string() + "/slam_latency_benchmark_" +
                          std::to_string(::getpid());
  std::filesystem::create_directories(dir);

  lidar_t sample;
  std::vector<Event> events;
  try {
    events = read_events(log, seconds, lag_ms, &sample);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slam_latency_benchmark: %s\n", e.what());
    return 1;
  }
  const auto scans = std::count_if(events.begin(), events.end(), [](const Event& e) { return e.lidar_utime >= 0; });
  if (scans == 0) {
    std::fprintf(stderr, "slam_latency_benchmark: no %s scans in %s\n", kChannels.lidar.c_str(), log.c_str());
    return 1;
  }
  const double span_s = 1e-6 * static_cast<double>(events.back().log_utime - events.front().log_utime);
  std::printf("log: %s\n%zu events (%ld scans of %d beams, %.1f Hz) over %.1f s, replayed at %.2fx real time on %s%s\n",
              log.c_str(), events.size(), static_cast<long>(scans), sample.num_ranges,
              span_s > 0 ? static_cast<double>(scans - 1) / span_s * speed : 0.0, span_s, speed, url.c_str(),
              lag_ms != 0.0 ? (", all but LIDAR " + std::to_string(lag_ms) + " ms later").c_str() : "");
  std::fflush(stdout);

  Receiver rx(url);
  lcm::LCM pub(url);
  if (!rx.good() || !pub.good()) {
    std::fprintf(stderr, "slam_latency_benchmark: cannot open LCM at %s\n", url.c_str());
    return 1;
  }
  std::vector<Row> rows;
  rows.push_back(baseline(rx, pub, sample, baseline_count));
  // Mapping-only reads its poses from TRUE_POSE: on its default input (SLAM_POSE) it publishes no pose.
  std::vector<std::pair<std::string, std::vector<std::string>>> modes = {
      {"full SLAM (filter)", {}},
      {"--mapping-only (TRUE_POSE)", {"--mapping-only", "--pose-channel", kChannels.true_pose}},
      {"full SLAM scan_match", {"--set", "slam.front_end=scan_match"}},
  };
  // Localization on the log's own map (LOG.map beside LOG.log), when there is one.
  const std::filesystem::path map_path = std::filesystem::path(log).replace_extension(".map");
  if (std::filesystem::exists(map_path))
    modes.push_back({"--localization-only LOG.map", {"--localization-only", map_path.string()}});
  for (const auto& [what, args] : modes) {
    rows.push_back(slam_latency(what, args, events, speed, url, dir, rx, pub));
    std::fprintf(stderr, "%s: done\n", what.c_str());
  }

  std::printf("\nLIDAR publish -> SLAM_POSE received, ms (target: p99 <= %.0f ms)\n", target_ms);
  std::printf("%-28s %6s %6s %8s %8s %8s %8s %6s %11s %6s %8s\n", "mode", "sent", "poses", "p50", "p90", "p99",
              "max", ">tgt", "slam ms/scn", "maps", "map KB");
  for (const Row& r : rows) {
    const auto over = std::count_if(r.ms.begin(), r.ms.end(), [&](double v) { return v > target_ms; });
    std::printf("%-28s %6zu %6zu %8.3f %8.3f %8.3f %8.3f %6ld", r.what.c_str(), r.sent, r.received,
                quantile(r.ms, 0.5), quantile(r.ms, 0.9), quantile(r.ms, 0.99), quantile(r.ms, 1.0),
                static_cast<long>(over));
    if (r.maps >= 0)
      std::printf(" %11.3f %6ld %8.1f", r.slam_ms_per_scan, static_cast<long>(r.maps),
                  r.maps > 0 ? 1e-3 * static_cast<double>(r.map_bytes) / static_cast<double>(r.maps) : 0.0);
    std::printf("%s\n", r.unmatched > 0 ? (" (" + std::to_string(r.unmatched) + " unmatched poses)").c_str() : "");
  }
  if (!dump.empty()) {
    std::ofstream f(dump);
    f << "mode,scan_utime,ms\n";
    for (const Row& r : rows)
      for (std::size_t i = 0; i < r.ms.size(); ++i)
        f << '"' << r.what << "\"," << (i < r.utimes.size() ? r.utimes[i] : -1) << ',' << r.ms[i] << '\n';
  }
  std::printf("\nslam ms/scn: slam_main's own time inside SlamSystem per processed scan; map KB: mean SLAM_MAP size\n");
  std::filesystem::remove_all(dir);
  return 0;
}
