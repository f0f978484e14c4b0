#include "robot/rplidar_driver.hpp"

#include <time.h>

#include <chrono>
#include <climits>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "robot/rplidar_msg.hpp"
#include "robot/rplidar_protocol.hpp"
#include "robot/serial_port.hpp"

namespace botlab::rplidar {

namespace {

using Clock = std::chrono::steady_clock;

int64_t wall_us() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

int ms(double s) { return static_cast<int>(s * 1e3); }

enum class SessionEnd { kStopped, kLost, kHealthError };

class Session {
 public:
  Session(const DriverOptions& opt, SerialLink& port, const std::atomic<bool>& stop,
          const std::function<void(const lidar_t&)>& publish, const std::function<void(const std::string&)>& log,
          DriverStats& stats, bool first)
      : opt_(opt), port_(port), stop_(stop), publish_(publish), log_(log), stats_(stats), first_(first) {}

  SessionEnd run() {
    stop_motor_commands();
    port_.flush_input();
    Health health;
    if (!request_health(&health)) {
      // A device that does not answer may be stuck mid-command: RESET once, then ask again.
      port_.write_all(build_request(kCmdReset));
      sleep_s(0.05);
      port_.flush_input();
      if (!request_health(&health)) return lost("no answer to GET_HEALTH");
    }
    if (health.status == HealthStatus::kError) {
      log_("health ERROR (code " + std::to_string(health.error_code) + "): stopping the motor and exiting");
      stop_motor();
      return SessionEnd::kHealthError;
    }
    if (health.status == HealthStatus::kWarning)
      log_("health warning (code " + std::to_string(health.error_code) + "): scanning anyway");
    DeviceInfo info;
    if (!request_info(&info)) return lost("no answer to GET_INFO");
    if (first_ || opt_.verbose) {
      char line[160];
      std::snprintf(line, sizeof line, "RPLIDAR model 0x%02X (series A%d), firmware %d.%02d, hardware %d, serial %s",
                    info.model, info.model_series(), info.firmware_major, info.firmware_minor, info.hardware,
                    info.serial_hex.c_str());
      log_(line);
    }
    bool express = opt_.mode == ScanMode::kExpress || (opt_.mode == ScanMode::kAuto && info.supports_express());
    if (opt_.mode == ScanMode::kExpress && !info.supports_express()) {
      log_("--mode express: this firmware has no EXPRESS_SCAN; using SCAN");
      express = false;
    }
    start_motor(info);
    if (!port_.write_all(express ? express_scan_request() : build_request(kCmdScan))) return lost("write failed");
    ResponseReader reader;
    std::vector<uint8_t> rest;
    if (!await_response(&reader, &rest)) return lost("no answer to " + std::string(express ? "EXPRESS_SCAN" : "SCAN"));
    const uint8_t want = express ? kTypeExpressScan : kTypeScan;
    if (reader.descriptor().data_type != want || reader.descriptor().send_mode != 1)
      return lost("unexpected scan response descriptor");
    if (first_ || opt_.verbose) log_(std::string("scanning (") + (express ? "express" : "standard") + " mode)");
    return stream(express, rest);
  }

 private:
  SessionEnd lost(const std::string& why) {
    if (stop_) {  // a signal came while waiting for an answer: still leave the motor stopped
      stop_motor();
      return SessionEnd::kStopped;
    }
    reason_ = why;
    return SessionEnd::kLost;
  }

 public:
  const std::string& reason() const { return reason_; }

 private:
  void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int64_t>(s * 1e6))); }

  void stop_motor_commands() {
    port_.write_all(build_request(kCmdStop));
    sleep_s(opt_.stop_settle_s);
  }

  // STOP ends a scan; the A1's motor stops with DTR set, the A2's with MOTOR_PWM 0.
  void stop_motor() {
    stop_motor_commands();
    if (pwm_motor_) port_.write_all(motor_pwm_request(0));
    port_.set_dtr(true);
  }

  void start_motor(const DeviceInfo& info) {
    pwm_motor_ = info.motor_by_pwm();
    if (!port_.set_dtr(false) && !pwm_motor_ && first_)
      log_("the port has no DTR line (not the A1's USB adapter?): the motor cannot be switched from here");
    if (pwm_motor_) port_.write_all(motor_pwm_request(kDefaultMotorPwm));
  }

  // Reads until reader holds a complete response; bytes after it go to *rest.
  bool await_response(ResponseReader* reader, std::vector<uint8_t>* rest) {
    const auto end = Clock::now() + std::chrono::milliseconds(ms(opt_.response_timeout_s));
    uint8_t buf[512];
    while (Clock::now() < end && !stop_) {
      const long n = port_.read_some(buf, sizeof buf, 50);
      if (n < 0) return false;
      std::size_t used = 0;
      if (n > 0 && reader->feed(buf, static_cast<std::size_t>(n), &used)) {
        if (rest) rest->assign(buf + used, buf + n);
        return true;
      }
    }
    return false;
  }

  bool request_health(Health* h) {
    ResponseReader r;
    return port_.write_all(build_request(kCmdGetHealth)) && await_response(&r, nullptr) &&
           r.descriptor().data_type == kTypeHealth && parse_health(r.payload(), h);
  }

  bool request_info(DeviceInfo* info) {
    ResponseReader r;
    return port_.write_all(build_request(kCmdGetInfo)) && await_response(&r, nullptr) &&
           r.descriptor().data_type == kTypeInfo && parse_info(r.payload(), info);
  }

  SessionEnd stream(bool express, const std::vector<uint8_t>& first_bytes) {
    ScanDecoder scan;
    ExpressDecoder exp;
    RevolutionAssembler assembler;
    const double byte_us = byte_time_us_for_baud(opt_.baud);
    std::vector<Sample> samples;
    std::vector<uint8_t> buf(4096);
    auto last_data = Clock::now();
    int64_t last_chunk_us = INT64_MIN;
    auto handle = [&](const uint8_t* data, std::size_t n, int64_t t) {
      samples.clear();
      const ChunkTiming timing{t, byte_us, last_chunk_us};
      last_chunk_us = t;
      const int errors = express ? exp.feed(data, n, timing, &samples) : scan.feed(data, n, timing, &samples);
      if (errors > 0) {
        stats_.sync_errors += errors;
        log_("sync/checksum error in the scan stream (" + std::to_string(stats_.sync_errors) +
             " so far): resynchronised, that revolution dropped");
      }
      for (const Sample& s : samples) {
        const int64_t dropped_before = assembler.stats().dropped_corrupt;
        if (auto rev = assembler.push(s)) {
          publish_(revolution_to_msg(*rev));
          ++stats_.revolutions;
        }
        stats_.dropped_revolutions += assembler.stats().dropped_corrupt - dropped_before;
      }
    };
    if (!first_bytes.empty()) handle(first_bytes.data(), first_bytes.size(), wall_us());
    while (true) {
      if (stop_) {
        stop_motor();
        return SessionEnd::kStopped;
      }
      const long n = port_.read_some(buf.data(), buf.size(), 100);
      if (n < 0) return lost("the device is gone (read failed / hang-up)");
      if (n == 0) {
        if (Clock::now() - last_data > std::chrono::milliseconds(ms(opt_.data_timeout_s)))
          return lost("no scan data for " + std::to_string(opt_.data_timeout_s) + " s");
        continue;
      }
      last_data = Clock::now();
      handle(buf.data(), static_cast<std::size_t>(n), wall_us());
    }
  }

  const DriverOptions& opt_;
  SerialLink& port_;
  const std::atomic<bool>& stop_;
  const std::function<void(const lidar_t&)>& publish_;
  const std::function<void(const std::string&)>& log_;
  DriverStats& stats_;
  bool first_;
  bool pwm_motor_ = false;
  std::string reason_;
};

}  // namespace

DriverExit run_driver(const DriverOptions& opt, const std::atomic<bool>& stop,
                      const std::function<void(const lidar_t&)>& publish,
                      const std::function<void(const std::string&)>& log, DriverStats* stats_out) {
  if (!SerialPort::baud_supported(opt.baud)) {
    log("--baud " + std::to_string(opt.baud) + " is not a rate this serial driver supports");
    return DriverExit::kFatal;
  }
  SerialPort port;
  return run_driver(opt, port, stop, publish, log, stats_out);
}

DriverExit run_driver(const DriverOptions& opt, SerialLink& port, const std::atomic<bool>& stop,
                      const std::function<void(const lidar_t&)>& publish,
                      const std::function<void(const std::string&)>& log, DriverStats* stats_out) {
  DriverStats local;
  DriverStats& stats = stats_out ? *stats_out : local;
  double backoff = opt.reconnect_min_s;
  bool had_session = false, said_waiting = false;
  while (!stop) {
    std::string err;
    if (!port.open(opt.port, opt.baud, &err)) {
      if (!said_waiting) log("cannot open " + err + "; retrying (back-off up to " +
                             std::to_string(opt.reconnect_max_s) + " s)");
      said_waiting = true;
      const auto until = Clock::now() + std::chrono::microseconds(static_cast<int64_t>(backoff * 1e6));
      while (!stop && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      backoff = std::min(2 * backoff, opt.reconnect_max_s);
      continue;
    }
    if (had_session) {
      ++stats.reconnects;
      log("reconnected to " + opt.port);
    }
    Session session(opt, port, stop, publish, log, stats, !had_session);
    const SessionEnd end = session.run();
    port.close();
    if (end == SessionEnd::kStopped) break;
    if (end == SessionEnd::kHealthError) return DriverExit::kHealthError;
    log("lost " + opt.port + " (" + session.reason() + "): reconnecting");
    had_session = true;
    said_waiting = true;  // the loss was said; retries stay quiet until the device is back
    backoff = opt.reconnect_min_s;
    // A device that answers but misbehaves must not be hammered: wait once before reopening.
    const auto until = Clock::now() + std::chrono::microseconds(static_cast<int64_t>(backoff * 1e6));
    while (!stop && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return DriverExit::kStopped;
}

}  // namespace botlab::rplidar
