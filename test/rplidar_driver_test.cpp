// rplidar_driver against the protocol emulator (test/rplidar_emulator.*) on a pseudo-terminal: what it
// publishes on LCM (ttl=0, ports 7900-7909) is compared with the revolutions of a log that went in;
// faults: sync and check errors mid-stream, the device unplugged and plugged back, health warning and
// error, SIGINT/SIGTERM, a second driver on the same port.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>

#include "rplidar_emulator.hpp"
#include "rplidar_test_util.hpp"

using namespace rplidar_test;
using rplidar_emu::Emulator;
using rplidar_emu::EmulatorConfig;
using rplidar_emu::EmuRevolution;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

constexpr uint8_t kCmdStop = 0x25, kCmdScan = 0x20, kCmdExpress = 0x82, kCmdHealth = 0x52, kCmdInfo = 0x50;
constexpr double kPeriodS = 0.1;   // 10 revolutions a second: about the A1's 2 kHz with the log's beams
constexpr int kRevolutions = 20;

std::string url(int port) { return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0"; }

std::vector<EmuRevolution> log_revolutions() {
  static const std::vector<EmuRevolution> revs = [] {
    const LogScans s = read_scans(source_log(), kRevolutions);
    std::vector<EmuRevolution> out;
    for (const auto& m : s.scans) out.push_back(revolution_of(m, kPeriodS));
    return out;
  }();
  return revs;
}

struct Rig {
  std::string dir, link, log;
  std::unique_ptr<Emulator> emu;
  std::unique_ptr<LidarCollector> lidar;
  std::unique_ptr<botlab_test::ChildProcess> driver;

  Rig(const std::string& name, int port, EmulatorConfig cfg = {}) {
    // This process's own directory: a driver left over from an interrupted run may still be retrying
    // its port, and must not find ours.
    dir = ::testing::TempDir() + "/rplidar_" + std::to_string(::getpid()) + "_" + name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    link = dir + "/ttyFAKE";
    log = dir + "/driver.txt";
    cfg.link_path = link;
    emu = std::make_unique<Emulator>(cfg, log_revolutions());
    std::string err;
    if (!emu->start(&err)) ADD_FAILURE() << err;
    lidar = std::make_unique<LidarCollector>(url(port), "LIDAR");
  }
  static std::unique_ptr<botlab_test::ChildProcess> driver_process(const std::string& link, const std::string& mode,
                                                                   int port, const std::string& log) {
    return std::make_unique<botlab_test::ChildProcess>(
        std::vector<std::string>{botlab_test::bin_path("rplidar_driver"), "--port", link, "--mode", mode,
                                 "--lcm-url", url(port), "--data-timeout", "3", "--reconnect-max", "0.4"},
        std::vector<std::string>{}, log);
  }
  void start_driver(const std::string& mode, int port) {
    driver = driver_process(link, mode, port, log);
    ASSERT_TRUE(driver->started());
  }
  std::string output() const { return read_text(log); }
  ~Rig() {
    driver.reset();
    emu.reset();
    std::error_code ec;
    if (!::testing::Test::HasFailure()) fs::remove_all(dir, ec);  // kept to look at when a test failed
  }
};

// Every message matches one of the revolutions, beam for beam, in clockwise order, with monotonic beam
// times spanning most of the period and utime = the first beam's time.
void check_messages(const std::vector<Received>& got, const Tolerance& tol, std::vector<int>* indices) {
  const auto revs = log_revolutions();
  for (std::size_t j = 0; j < got.size(); ++j) {
    const lidar_t& m = got[j].msg;
    const int k = match_index(m, revs, tol);
    indices->push_back(k);
    if (k < 0) {
      std::string why = "no revolution of that size";
      for (const auto& r : revs)
        if (static_cast<int>(r.beams.size()) == m.num_ranges && !matches(m, r, tol, &why)) break;
      ADD_FAILURE() << "message " << j << " matches no revolution: " << why;
      continue;
    }
    EXPECT_EQ(m.utime, m.times.front());
    for (int i = 1; i < m.num_ranges; ++i) {
      EXPECT_GE(m.thetas[i] + tol.angle_deg * M_PI / 180, m.thetas[i - 1]) << "message " << j << " beam " << i;
      EXPECT_GE(m.times[i], m.times[i - 1]) << "message " << j << " beam " << i;
    }
    // Spread over the revolution, not stamped at once. The pty delivers in bursts when the machine is
    // loaded, and the driver then spreads a burst at the line rate: express revolutions (less than half
    // the line's capacity) then span less than half the period; late writes stretch them.
    const double span_s = 1e-6 * static_cast<double>(m.times.back() - m.times.front());
    EXPECT_GT(span_s, 0.3 * kPeriodS) << "message " << j;
    EXPECT_LT(span_s, 3.0 * kPeriodS) << "message " << j;
  }
}

// Consecutive messages are consecutive revolutions (the emulator loops over them).
void expect_consecutive(const std::vector<int>& idx, int allowed_gaps) {
  int gaps = 0;
  for (std::size_t j = 1; j < idx.size(); ++j)
    if (idx[j] >= 0 && idx[j - 1] >= 0 && idx[j] != (idx[j - 1] + 1) % kRevolutions) ++gaps;
  EXPECT_LE(gaps, allowed_gaps);
}

}  // namespace

// --mode auto on an A1 firmware without EXPRESS_SCAN (1.16): standard SCAN, exact to its quantisation.
TEST(RplidarDriver, StandardScanPublishesTheRevolutionsThatWentIn) {
  EmulatorConfig cfg;
  cfg.firmware_minor = 16;
  Rig rig("standard", 7900, cfg);
  ASSERT_TRUE(rig.lidar->good());
  rig.start_driver("auto", 7900);
  ASSERT_TRUE(rig.lidar->wait_for(12, 20s)) << rig.output();
  rig.driver->stop();
  std::vector<int> idx;
  check_messages(rig.lidar->all(), standard_tolerance(), &idx);
  expect_consecutive(idx, 0);
  EXPECT_GE(rig.emu->commands(kCmdHealth), 1);
  EXPECT_GE(rig.emu->commands(kCmdInfo), 1);
  EXPECT_GE(rig.emu->commands(kCmdScan), 1);
  EXPECT_EQ(rig.emu->commands(kCmdExpress), 0);
  EXPECT_NE(rig.output().find("standard mode"), std::string::npos) << rig.output();
}

TEST(RplidarDriver, ExpressScanPublishesTheRevolutionsThatWentIn) {
  Rig rig("express", 7901);
  rig.start_driver("express", 7901);
  ASSERT_TRUE(rig.lidar->wait_for(12, 20s)) << rig.output();
  rig.driver->stop();
  std::vector<int> idx;
  check_messages(rig.lidar->all(), express_tolerance(), &idx);
  expect_consecutive(idx, 0);
  EXPECT_GE(rig.emu->commands(kCmdExpress), 1);
  EXPECT_EQ(rig.emu->commands(kCmdScan), 0);
}

// A stray byte and a broken check bit (checksum in express mode) mid-revolution: each is counted,
// the driver resynchronises and loses only the revolution the fault is in.
TEST(RplidarDriver, SyncAndCheckErrorsCostOnlyTheirRevolution) {
  int port = 7902;
  for (const std::string mode : {"scan", "express"}) {
    SCOPED_TRACE(mode);
    Rig rig("faults_" + mode, port, EmulatorConfig{});
    rig.start_driver(mode, port++);
    ASSERT_TRUE(rig.lidar->wait_for(3, 20s)) << rig.output();
    rig.emu->inject(rplidar_emu::Fault::kStrayByte);
    ASSERT_TRUE(rig.lidar->wait_for(7, 20s)) << rig.output();
    rig.emu->inject(rplidar_emu::Fault::kBadCheck);
    ASSERT_TRUE(rig.lidar->wait_for(11, 20s)) << rig.output();
    rig.driver->stop();
    std::vector<int> idx;
    const auto got = rig.lidar->all();
    check_messages(got, mode == "scan" ? standard_tolerance() : express_tolerance(), &idx);
    // The faulted revolutions are exactly the ones missing.
    std::vector<int> faulted;
    for (const auto& s : rig.emu->sent())
      if (s.faulted) faulted.push_back(s.index);
    ASSERT_EQ(faulted.size(), 2u);
    for (int f : faulted) EXPECT_EQ(std::count(idx.begin(), idx.end(), f), 0) << "revolution " << f << " published";
    int gaps = 0;
    for (std::size_t j = 1; j < idx.size(); ++j) {
      const int missing = (idx[j] - idx[j - 1] - 1 + kRevolutions) % kRevolutions;
      EXPECT_LE(missing, 1) << "after message " << j - 1;
      gaps += missing;
    }
    EXPECT_EQ(gaps, 2);
    const std::string out = rig.output();
    EXPECT_EQ(count_of(out, "sync/checksum error"), 2) << out;
    EXPECT_NE(out.find("2 sync errors"), std::string::npos) << out;
  }
}

// The device unplugged (pty closed, link gone) and plugged back as another pty behind the same path:
// the driver says so once each way, waits with a bounded back-off and streams again.
TEST(RplidarDriver, ReconnectsWhenTheDeviceComesBack) {
  Rig rig("replug", 7904);
  rig.start_driver("scan", 7904);
  ASSERT_TRUE(rig.lidar->wait_for(3, 20s)) << rig.output();
  rig.emu->unplug();
  ASSERT_TRUE(wait_until([&] { return rig.output().find("lost ") != std::string::npos; }, 10s)) << rig.output();
  std::this_thread::sleep_for(1s);  // several attempts at the missing path (back-off 0.1 .. 0.4 s)
  std::string err;
  ASSERT_TRUE(rig.emu->plug(&err)) << err;
  const auto before = rig.lidar->count();
  const auto plugged = std::chrono::steady_clock::now();
  ASSERT_TRUE(rig.lidar->wait_for(before + 3, 20s)) << rig.output();
  // Back within the longest back-off plus a revolution or two and the slack of a loaded machine.
  EXPECT_LT(std::chrono::duration<double>(rig.lidar->all()[before].at - plugged).count(), 5.0);
  EXPECT_TRUE(rig.driver->alive());
  rig.driver->stop();
  const std::string out = rig.output();
  EXPECT_EQ(count_of(out, "lost "), 1) << out;
  EXPECT_EQ(count_of(out, "reconnected"), 1) << out;
  EXPECT_LE(count_of(out, "cannot open"), 1) << out;
}

TEST(RplidarDriver, HealthWarningIsReportedAndScanningGoesOn) {
  Rig rig("warning", 7905);
  rig.emu->set_health(1, 0x0102);
  rig.start_driver("scan", 7905);
  ASSERT_TRUE(rig.lidar->wait_for(3, 20s)) << rig.output();
  rig.driver->stop();
  EXPECT_NE(rig.output().find("health warning (code 258)"), std::string::npos) << rig.output();
}

// Health error at start, and an error that halts a scanning device: reported, STOP sent, exit non-zero.
TEST(RplidarDriver, HealthErrorStopsTheMotorAndExitsNonZero) {
  {
    Rig rig("error_start", 7906);
    rig.emu->set_health(2, 0x8001);
    rig.start_driver("scan", 7906);
    const int status = rig.driver->wait_for(20s);
    EXPECT_EQ(status, 3) << rig.output();
    EXPECT_EQ(rig.emu->commands(kCmdScan), 0);
    const auto cmds = rig.emu->command_log();
    ASSERT_FALSE(cmds.empty());
    EXPECT_EQ(cmds.back(), kCmdStop);
    EXPECT_NE(rig.output().find("health ERROR (code 32769)"), std::string::npos) << rig.output();
    EXPECT_EQ(rig.lidar->count(), 0u);
  }
  {
    Rig rig("error_running", 7907);
    rig.start_driver("scan", 7907);
    ASSERT_TRUE(rig.lidar->wait_for(3, 20s)) << rig.output();
    rig.emu->set_health(2, 7);  // the device halts; the driver asks why when the stream stops
    const int status = rig.driver->wait_for(20s);
    EXPECT_EQ(status, 3) << rig.output();
    EXPECT_EQ(rig.emu->command_log().back(), kCmdStop);
    EXPECT_FALSE(rig.emu->scanning());
  }
}

// SIGINT and SIGTERM: the driver sends STOP (and sets DTR, which a pty cannot show) before exiting 0.
TEST(RplidarDriver, SignalsStopTheMotorBeforeExit) {
  int port = 7908;
  for (int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    Rig rig("signal" + std::to_string(sig), port);
    rig.start_driver("scan", port++);
    ASSERT_TRUE(rig.lidar->wait_for(2, 20s)) << rig.output();
    ASSERT_TRUE(rig.emu->scanning());
    const int stops_before = rig.emu->commands(kCmdStop);
    rig.driver->signal(sig);
    EXPECT_EQ(rig.driver->wait_for(10s), 0) << rig.output();
    EXPECT_EQ(rig.emu->commands(kCmdStop), stops_before + 1);
    EXPECT_EQ(rig.emu->command_log().back(), kCmdStop);
    EXPECT_FALSE(rig.emu->scanning());
    EXPECT_NE(rig.output().find("stopped, motor off"), std::string::npos) << rig.output();
  }
}

// A second driver started on a port in use waits (the port's lock) instead of stealing bytes.
TEST(RplidarDriver, ASecondDriverOnThePortWaits) {
  Rig rig("second", 7912);
  rig.start_driver("scan", 7912);
  ASSERT_TRUE(rig.lidar->wait_for(2, 20s)) << rig.output();
  const std::string log2 = rig.dir + "/second.txt";
  auto second = Rig::driver_process(rig.link, "scan", 7913, log2);
  ASSERT_TRUE(wait_until([&] { return read_text(log2).find("busy") != std::string::npos; }, 10s)) << read_text(log2);
  const auto before = rig.lidar->count();
  ASSERT_TRUE(rig.lidar->wait_for(before + 5, 20s)) << rig.output();
  EXPECT_TRUE(second->alive());
  second->stop();
  rig.driver->stop();
  std::vector<int> idx;
  check_messages(rig.lidar->all(), standard_tolerance(), &idx);
  expect_consecutive(idx, 0);
  EXPECT_EQ(count_of(rig.output(), "lost "), 0) << rig.output();
}
