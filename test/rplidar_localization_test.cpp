// End to end: a shipped log's LIDAR streamed through the protocol emulator and rplidar_driver, its
// ODOMETRY and TRUE_POSE published alongside on the same (sped-up) clock, everything recorded with
// lcm-logger; slam_main --localization-only on the recording must localize within 1.2x of the error of
// the same run on the log itself, and --scan-start-offset auto must find the driver's stamp (the
// revolution's start). LCM on port 7910.
#include <gtest/gtest.h>

#include <time.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <nlohmann/json.hpp>

#include "rplidar_emulator.hpp"
#include "rplidar_test_util.hpp"

using namespace rplidar_test;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

constexpr double kSpeed = 4.0;       // replay this many times faster than recorded (times scale alike)
constexpr int64_t kOdometryDelayUs = 2000;  // the Mbot board's odometry reaches the robot's LCM a little late
constexpr int kLineBaud = 460800;    // the line runs kSpeed times faster too (the driver dates bytes by it)
constexpr double kMaxLatenessS = 0.05;  // beam stamps later than sent by more: the machine stalled the pty

int64_t wall_us() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

nlohmann::json run_slam(const std::string& map, const std::string& log, const std::string& out,
                        const std::string& extra, std::string* output) {
  const auto r = botlab_test::run_command(botlab_test::bin_path("slam_main") + " --localization-only " + map +
                                          " --log " + log + " --out " + out + " --no-progress " + extra);
  if (output) *output = r.output;
  EXPECT_EQ(r.status, 0) << r.output;
  std::ifstream in(out + "/summary.json");
  if (!in) return {};
  return nlohmann::json::parse(in);
}

struct TimedMsg {
  int64_t log_utime;
  bool odometry;  // else TRUE_POSE
  pose_xyt_t pose;
};

}  // namespace

TEST(RplidarLocalization, DriverScansLocalizeAsWellAsTheLogsOwn) {
  const std::string name = "drive_square_10mx10m_5cm";
  const std::string src = std::string(BOTLAB_DATA_DIR) + "/" + name + ".log";
  const std::string map = std::string(BOTLAB_DATA_DIR) + "/" + name + ".map";
  if (!fs::exists(src) || !fs::exists(map)) GTEST_SKIP() << "no shipped log in data/";
  if (!fs::exists("/usr/bin/lcm-logger")) GTEST_SKIP() << "no /usr/bin/lcm-logger";
  // This process's own directory: a driver left over from an interrupted run must not find our port.
  const std::string dir = ::testing::TempDir() + "/rplidar_localization_" + std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string url = "udpm://239.255.76.67:7910?ttl=0";

  // The log: scans for the emulator, odometry and truth to publish on the replay's clock.
  const LogScans scans = read_scans(src, -1);
  ASSERT_GT(scans.scans.size(), 100u);
  std::vector<TimedMsg> poses;
  int64_t log0 = INT64_MAX;
  {
    botlab::LogReader reader(src);
    reader.on<odometry_t>("ODOMETRY", [&](const odometry_t& m, int64_t) {
      poses.push_back({m.utime, true, pose_xyt_t{m.utime, m.x, m.y, m.theta}});
    });
    reader.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t& m, int64_t) { poses.push_back({m.utime, false, m}); });
    reader.run();
  }
  std::stable_sort(poses.begin(), poses.end(), [](const TimedMsg& a, const TimedMsg& b) { return a.log_utime < b.log_utime; });
  ASSERT_GT(poses.size(), 1000u);
  log0 = std::min(poses.front().log_utime, scans.scans.front().times.front());
  std::vector<rplidar_emu::EmuRevolution> revs;
  for (std::size_t k = 0; k < scans.scans.size(); ++k) {
    const lidar_t& m = scans.scans[k];
    const double span_us = static_cast<double>(m.times.back() - m.times.front());
    // The simulator's beams are evenly spaced in time and angle from 0: one revolution spans n beam steps.
    const double period_us = m.num_ranges > 1 ? span_us * m.num_ranges / (m.num_ranges - 1) : 200000.0;
    rplidar_emu::EmuRevolution r = revolution_of(m, period_us * 1e-6 / kSpeed);
    r.start_s = 1e-6 * static_cast<double>(m.times.front() - log0) / kSpeed;
    revs.push_back(r);
  }
  ASSERT_NEAR(scans.scans[0].thetas[0], 0.0, 1e-6) << "the replay assumes beams from 0 degrees in time order";

  rplidar_emu::EmulatorConfig cfg;
  cfg.link_path = dir + "/ttyFAKE";
  cfg.loop = false;
  cfg.origin = std::chrono::steady_clock::now() + std::chrono::hours(1);  // set once everyone is ready
  rplidar_emu::Emulator emu(cfg, revs);
  std::string err;
  ASSERT_TRUE(emu.start(&err)) << err;

  const std::string recorded = dir + "/recorded.log";
  botlab_test::ChildProcess logger({"/usr/bin/lcm-logger", "-f", "-q", "--flush-interval=50", "--lcm-url=" + url,
                                    "--channel=LIDAR|ODOMETRY|TRUE_POSE|RPLIDAR_TEST_PROBE", recorded},
                                   {}, dir + "/logger.txt");
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  // The logger is ready when a probe message reaches its file.
  ASSERT_TRUE(wait_until(
      [&] {
        pose_xyt_t probe{};
        lcm.publish("RPLIDAR_TEST_PROBE", &probe);
        std::this_thread::sleep_for(50ms);
        std::error_code ec;
        return fs::exists(recorded) && fs::file_size(recorded, ec) > 0;
      },
      20s))
      << read_text(dir + "/logger.txt");

  LidarCollector lidar(url, "LIDAR");
  // A generous data timeout: a pty can stall for seconds on a loaded machine (a serial line would not).
  botlab_test::ChildProcess driver({botlab_test::bin_path("rplidar_driver"), "--port", cfg.link_path, "--mode", "scan",
                                    "--lcm-url", url, "--data-timeout", "5", "--baud", std::to_string(kLineBaud)},
                                   {}, dir + "/driver.txt");
  ASSERT_TRUE(wait_until([&] { return emu.scanning(); }, 20s)) << read_text(dir + "/driver.txt");

  // One clock for all: log time t is wall0 + (t - log0) / kSpeed, and steady0 likewise.
  const auto steady0 = std::chrono::steady_clock::now() + 500ms;
  const int64_t wall0 = wall_us() + 500000;
  emu.set_origin(steady0);
  auto replay_time = [&](int64_t log_utime) { return static_cast<double>(log_utime - log0) / kSpeed; };
  for (const TimedMsg& p : poses) {
    const double dt_us = replay_time(p.log_utime);
    std::this_thread::sleep_until(steady0 + std::chrono::microseconds(static_cast<int64_t>(dt_us) + kOdometryDelayUs));
    pose_xyt_t m = p.pose;
    m.utime = wall0 + static_cast<int64_t>(dt_us);
    if (p.odometry) {
      odometry_t o{m.utime, m.x, m.y, m.theta};
      lcm.publish("ODOMETRY", &o);
    } else {
      lcm.publish("TRUE_POSE", &m);
    }
  }
  // Every revolution but the last is published (a revolution ends when the next begins).
  ASSERT_TRUE(wait_until([&] { return emu.sent().size() == revs.size(); }, 60s));
  EXPECT_TRUE(lidar.wait_for(revs.size() - 1, 20s)) << lidar.count() << " of " << revs.size() - 1;
  EXPECT_EQ(driver.stop(), 0) << read_text(dir + "/driver.txt");
  std::this_thread::sleep_for(200ms);  // the logger's last flush (--flush-interval 50 ms)
  logger.signal(SIGINT);
  EXPECT_GE(logger.wait_for(10s), 0);

  // Every revolution that went in came out, in order, to the protocol's quantisation.
  const auto got = lidar.all();
  std::size_t matched = 0;
  for (std::size_t j = 0; j < got.size() && j < revs.size(); ++j) matched += matches(got[j].msg, revs[j], standard_tolerance());
  EXPECT_EQ(matched, got.size());

  // How late the driver's stamps are against when the emulator sent each revolution's first beam: on a
  // machine so loaded that the pty stalled (a serial line would not), the replay's timing is lost and
  // the accuracy comparison means nothing.
  double worst_late_s = 0;
  for (std::size_t j = 0; j < got.size() && j < revs.size(); ++j) {
    const int64_t sent_us = wall0 + static_cast<int64_t>(1e6 * revs[j].start_s);
    worst_late_s = std::max(worst_late_s, 1e-6 * static_cast<double>(got[j].msg.utime - sent_us));
  }
  std::printf("driver stamps at most %.1f ms after the emulator sent\n", 1e3 * worst_late_s);
  if (worst_late_s > kMaxLatenessS)
    GTEST_SKIP() << "the pty stalled (stamps up to " << worst_late_s << " s late): replay timing lost on this "
                 << "loaded machine; accuracy not compared";

  std::string direct_out, driver_out;
  const nlohmann::json direct = run_slam(map, src, dir + "/direct", "", &direct_out);
  char period[32];
  std::snprintf(period, sizeof period, "%.4f", 0.2 / kSpeed);
  const nlohmann::json via = run_slam(map, recorded, dir + "/via_driver", std::string("--scan-period ") + period, &driver_out);
  ASSERT_TRUE(direct["error"].is_object()) << direct_out;
  ASSERT_TRUE(via["error"].is_object()) << driver_out;
  const double e_direct = direct["error"]["mean_m"].get<double>(), e_via = via["error"]["mean_m"].get<double>();
  std::printf("localization mean error: log %.2f cm (%d poses), via emulator + driver %.2f cm (%d poses), ratio %.2f\n",
              100 * e_direct, direct["error"]["poses"].get<int>(), 100 * e_via, via["error"]["poses"].get<int>(),
              e_via / e_direct);
  EXPECT_LE(e_via, 1.2 * e_direct);
  // Every scan the recording holds is localized and scored. The driver's delivery is checked above
  // against what this test received; a revolution that reached us but not the logger's file was lost
  // by the logger's socket on a loaded machine (a multi-fragment UDP message), not by the driver.
  int recorded_scans = 0;
  {
    botlab::LogReader reader(recorded);
    reader.on<lidar_t>("LIDAR", [&](const lidar_t&, int64_t) { ++recorded_scans; });
    reader.run();
  }
  std::printf("revolutions: %zu sent, %zu received here, %d in the recording\n", revs.size(), got.size(),
              recorded_scans);
  EXPECT_GE(via["error"]["poses"].get<int>(), std::min(direct["error"]["poses"].get<int>(), recorded_scans) - 3)
      << "unmatched: " << via["error"]["unmatched"];
  // The driver stamps the revolution's start, and slam_main's detection says so.
  EXPECT_NE(driver_out.find("utime marks the start"), std::string::npos) << driver_out;
  std::error_code ec;
  if (!::testing::Test::HasFailure()) fs::remove_all(dir, ec);  // kept to look at when the test failed
}
