// The driver's session logic over a scripted serial link (no pty, no LCM): the order of requests, the
// motor (DTR on the A1, MOTOR_PWM on the A2) on start, on a stop request and on a health error, the mode
// auto picks, and revolutions published from the stream.
#include <gtest/gtest.h>

#include <deque>

#include "robot/rplidar_driver.hpp"
#include "robot/rplidar_protocol.hpp"

using namespace botlab;
using namespace botlab::rplidar;

namespace {

// A device that answers from a script: health, info, a SCAN stream of `revolutions` revolutions of
// `beams` samples; when it has nothing more to send it raises the stop flag (a user's Ctrl-C).
class ScriptedLidar : public SerialLink {
 public:
  uint8_t model = 0x18, fw_major = 1, fw_minor = 29, health = 0;
  int revolutions = 3, beams = 100;
  std::atomic<bool>* stop = nullptr;
  std::vector<uint8_t> requests;  // command bytes, in order
  std::vector<uint16_t> pwm;      // MOTOR_PWM values
  std::vector<bool> dtr;          // set_dtr calls

  bool open(const std::string&, int, std::string*) override { return true; }
  void close() override {}
  bool write_all(const std::vector<uint8_t>& b) override {
    if (b.size() < 2 || b[0] != 0xA5) return true;
    const uint8_t cmd = b[1];
    requests.push_back(cmd);
    if (cmd == kCmdMotorPwm && b.size() >= 5) pwm.push_back(static_cast<uint16_t>(b[3] | b[4] << 8));
    if (cmd == kCmdGetHealth) reply(kTypeHealth, false, {health, 0x01, 0x00});
    if (cmd == kCmdGetInfo) {
      std::vector<uint8_t> p = {model, fw_minor, fw_major, 7};
      p.resize(20, 0xAB);
      reply(kTypeInfo, false, p);
    }
    if (cmd == kCmdExpressScan) reply(kTypeExpressScan, true, {}, 84);
    if (cmd == kCmdScan) {
      reply(kTypeScan, true, {}, 5);
      for (int r = 0; r < revolutions; ++r)
        for (int i = 0; i < beams; ++i) {
          const int q6 = i * 360 * 64 / beams, d = 4000 + i;
          const bool s = i == 0;
          for (uint8_t x : {static_cast<uint8_t>(10 << 2 | (s ? 1 : 2)), static_cast<uint8_t>((q6 & 0x7F) << 1 | 1),
                            static_cast<uint8_t>(q6 >> 7), static_cast<uint8_t>(d & 0xFF), static_cast<uint8_t>(d >> 8)})
            out.push_back(x);
        }
    }
    return true;
  }
  long read_some(uint8_t* buf, std::size_t cap, int) override {
    if (out.empty()) {
      if (requests.size() > 0 && (requests.back() == kCmdScan || requests.back() == kCmdExpressScan)) *stop = true;
      return 0;
    }
    std::size_t n = 0;
    while (n < cap && n < 64 && !out.empty()) {
      buf[n++] = out.front();
      out.pop_front();
    }
    return static_cast<long>(n);
  }
  void flush_input() override { out.clear(); }
  bool set_dtr(bool on) override {
    dtr.push_back(on);
    return true;
  }

 private:
  void reply(uint8_t type, bool multiple, const std::vector<uint8_t>& payload, uint32_t len = 0) {
    const uint32_t word = (multiple ? len : static_cast<uint32_t>(payload.size())) | (multiple ? 1u << 30 : 0u);
    for (uint8_t x : {uint8_t{0xA5}, uint8_t{0x5A}, static_cast<uint8_t>(word), static_cast<uint8_t>(word >> 8),
                      static_cast<uint8_t>(word >> 16), static_cast<uint8_t>(word >> 24), type})
      out.push_back(x);
    out.insert(out.end(), payload.begin(), payload.end());
  }
  std::deque<uint8_t> out;
};

struct SessionRun {
  DriverExit exit;
  std::vector<lidar_t> published;
  std::vector<std::string> log;
};

SessionRun run(ScriptedLidar& dev, ScanMode mode) {
  std::atomic<bool> stop{false};
  dev.stop = &stop;
  DriverOptions opt;
  opt.mode = mode;
  opt.stop_settle_s = 0.0;
  opt.response_timeout_s = 0.5;
  SessionRun r;
  r.exit = run_driver(opt, dev, stop, [&](const lidar_t& m) { r.published.push_back(m); },
                      [&](const std::string& l) { r.log.push_back(l); });
  return r;
}

std::size_t last_index(const std::vector<uint8_t>& v, uint8_t x) {
  for (std::size_t i = v.size(); i-- > 0;)
    if (v[i] == x) return i;
  return std::string::npos;
}

}  // namespace

TEST(RplidarSession, A1ScanMotorByDtrAndStopOnRequest) {
  ScriptedLidar dev;
  dev.fw_minor = 16;  // before EXPRESS_SCAN: auto means SCAN
  const SessionRun r = run(dev, ScanMode::kAuto);
  EXPECT_EQ(r.exit, DriverExit::kStopped);
  // STOP first, then health and info, the motor on (DTR cleared), SCAN; STOP again at the end, motor off.
  ASSERT_GE(dev.requests.size(), 5u);
  EXPECT_EQ(dev.requests[0], kCmdStop);
  EXPECT_EQ(dev.requests[1], kCmdGetHealth);
  EXPECT_EQ(dev.requests[2], kCmdGetInfo);
  EXPECT_EQ(dev.requests[3], kCmdScan);
  EXPECT_EQ(dev.requests.back(), kCmdStop);
  ASSERT_EQ(dev.dtr.size(), 2u);
  EXPECT_FALSE(dev.dtr[0]);  // DTR low: the A1 adapter's motor runs
  EXPECT_TRUE(dev.dtr[1]);   // DTR high: stopped
  EXPECT_TRUE(dev.pwm.empty());
  // Three revolutions streamed from a start flag: the first two are complete (the third never ends).
  ASSERT_EQ(r.published.size(), 2u);
  for (const auto& m : r.published) {
    EXPECT_EQ(m.num_ranges, dev.beams);
    EXPECT_EQ(m.utime, m.times.front());
    EXPECT_NEAR(m.ranges[3], (4000 + 3) / 4.0 * 1e-3, 1e-6);
  }
}

TEST(RplidarSession, A2MotorByPwm) {
  ScriptedLidar dev;
  dev.model = 0x28;
  const SessionRun r = run(dev, ScanMode::kScan);
  EXPECT_EQ(r.exit, DriverExit::kStopped);
  ASSERT_EQ(dev.pwm.size(), 2u);
  EXPECT_EQ(dev.pwm[0], kDefaultMotorPwm);
  EXPECT_EQ(dev.pwm[1], 0);
  EXPECT_LT(last_index(dev.requests, kCmdScan), last_index(dev.requests, kCmdMotorPwm));
  EXPECT_EQ(r.published.size(), 2u);
}

TEST(RplidarSession, AutoPicksExpressWhereTheFirmwareHasIt) {
  ScriptedLidar dev;  // A1 firmware 1.29
  const SessionRun r = run(dev, ScanMode::kAuto);
  EXPECT_EQ(r.exit, DriverExit::kStopped);
  EXPECT_NE(last_index(dev.requests, kCmdExpressScan), std::string::npos);
  EXPECT_EQ(last_index(dev.requests, kCmdScan), std::string::npos);
}

TEST(RplidarSession, HealthErrorStopsTheMotorAndEnds) {
  ScriptedLidar dev;
  dev.health = 2;
  const SessionRun r = run(dev, ScanMode::kScan);
  EXPECT_EQ(r.exit, DriverExit::kHealthError);
  EXPECT_EQ(last_index(dev.requests, kCmdScan), std::string::npos);
  EXPECT_EQ(dev.requests.back(), kCmdStop);
  ASSERT_FALSE(dev.dtr.empty());
  EXPECT_TRUE(dev.dtr.back());
  bool said = false;
  for (const auto& l : r.log) said = said || l.find("health ERROR (code 1)") != std::string::npos;
  EXPECT_TRUE(said);
}
