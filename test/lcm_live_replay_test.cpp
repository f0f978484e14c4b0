// One live test: a small log (made here with LogWriter) is replayed with lcm-logplayer and recorded
// with lcm-logger, both on udpm with ttl=0 on this test's own port; the recording must hold the same
// messages (channels and payload bytes, in order). Bounded waits; only our own children are signalled.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <thread>

#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/timestamp_t.hpp>

#include "common/lcm_log.hpp"
#include "test_process.hpp"

using namespace botlab;
using namespace botlab_test;
using namespace std::chrono_literals;

namespace {
const char* kUrl = "udpm://239.255.76.67:7710?ttl=0";
const char* kLogger = "/usr/bin/lcm-logger";
const char* kPlayer = "/usr/bin/lcm-logplayer";
const char* kProbe = "LIVE_TEST_PROBE";

struct Event {
  std::string channel;
  std::vector<uint8_t> data;
};

std::vector<Event> read_events(const std::string& path) {
  std::vector<Event> out;
  LogReader r(path);
  r.set_warning_sink([](const std::string&) {});
  r.on_any([&](const std::string& ch, const void* d, int len, int64_t) {
    if (ch == kProbe || ch == "LCM_SELF_TEST") return;
    const auto* b = static_cast<const uint8_t*>(d);
    out.push_back({ch, std::vector<uint8_t>(b, b + len)});
  });
  r.run();
  return out;
}

int64_t file_size(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? static_cast<int64_t>(st.st_size) : -1;
}

void make_log(const std::string& path) {
  LogWriter w(path);
  int64_t t = 1000000;
  for (int i = 0; i < 20; ++i, t += 10000) {
    pose_xyt_t p{t, 0.1f * i, -0.2f * i, 0.01f * i};
    w.write("TRUE_POSE", t, p);
    odometry_t o{t, 0.1f * i, 0.0f, 0.0f};
    w.write("ODOMETRY", t + 1000, o);
    if (i % 5 == 0) {
      lidar_t l{};
      l.utime = t;
      l.num_ranges = 300;  // bigger than one UDP datagram: LCM fragments it
      for (int k = 0; k < 300; ++k) {
        l.ranges.push_back(1.0f + 0.01f * k);
        l.thetas.push_back(0.02f * k);
        l.times.push_back(t + 600 * k);
        l.intensities.push_back(0.0f);
      }
      w.write("LIDAR", t + 2000, l);
    }
  }
  timestamp_t ts{t};
  w.write("MBOT_TIMESYNC", t, ts);
}
}  // namespace

TEST(LcmLive, LogplayerToLoggerKeepsEveryMessage) {
  if (!file_exists(kLogger) || !file_exists(kPlayer)) GTEST_SKIP() << "LCM tools not installed";
  const std::string src = ::testing::TempDir() + "/live_src.log", rec = ::testing::TempDir() + "/live_rec.log";
  make_log(src);
  const std::vector<Event> sent = read_events(src);
  ASSERT_EQ(sent.size(), 45u);
  std::remove(rec.c_str());
  const std::vector<std::string> env = {std::string("LCM_DEFAULT_URL=") + kUrl};

  // The logger first; it is ready once a probe we publish reaches its file.
  ChildProcess logger({kLogger, "-f", "--flush-interval=20", std::string("--lcm-url=") + kUrl, rec}, env);
  ASSERT_TRUE(logger.started());
  lcm::LCM lcm(kUrl);
  ASSERT_TRUE(lcm.good()) << "cannot open " << kUrl;
  timestamp_t probe{0};
  bool ready = false;
  for (auto end = std::chrono::steady_clock::now() + 5s; std::chrono::steady_clock::now() < end;) {
    lcm.publish(kProbe, &probe);
    std::this_thread::sleep_for(50ms);
    if (file_size(rec) > 0) {
      ready = true;
      break;
    }
  }
  ASSERT_TRUE(ready) << "lcm-logger did not record within 5 s";
  ASSERT_EQ(logger.wait_for(0ms), -1) << "lcm-logger exited";

  ChildProcess player({kPlayer, std::string("--lcm-url=") + kUrl, src}, env);
  ASSERT_TRUE(player.started());
  ASSERT_EQ(player.wait_for(10s), 0) << "lcm-logplayer did not finish in 10 s";

  // Wait (bounded) until the recording holds as many messages as were sent, then stop the logger.
  std::vector<Event> got;
  for (auto end = std::chrono::steady_clock::now() + 3s; std::chrono::steady_clock::now() < end;) {
    got = read_events(rec);
    if (got.size() >= sent.size()) break;
    std::this_thread::sleep_for(50ms);
  }
  logger.signal(SIGINT);
  EXPECT_EQ(logger.wait_for(3s), 0) << "lcm-logger did not stop on SIGINT";
  got = read_events(rec);

  ASSERT_EQ(got.size(), sent.size());
  for (size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(got[i].channel, sent[i].channel) << "message " << i;
    EXPECT_EQ(got[i].data, sent[i].data) << "message " << i << " on " << sent[i].channel;
  }
}
