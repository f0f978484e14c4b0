#pragma once
// The RPLIDAR driver's session logic over a serial port: health and info, motor, scan start, the
// sample stream into revolutions, reconnection with a bounded back-off, and the motor stopped on exit.
// The protocol itself is robot/rplidar_protocol.hpp; publishing is the caller's (a callback).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include <lcmtypes/lidar_t.hpp>

#include "robot/serial_port.hpp"

namespace botlab::rplidar {

enum class ScanMode { kScan, kExpress, kAuto };

struct DriverOptions {
  std::string port = "/dev/ttyUSB0";
  int baud = 115200;
  ScanMode mode = ScanMode::kAuto;
  double response_timeout_s = 1.0;   // a request's answer (GET_HEALTH, GET_INFO, the scan descriptor)
  double data_timeout_s = 1.0;       // no scan bytes for this long: the device is lost (or stopped on error)
  double reconnect_min_s = 0.1;      // back-off between attempts to open the port: doubles up to max
  double reconnect_max_s = 2.0;
  double stop_settle_s = 0.01;       // after STOP the device needs >= 1 ms before the next request
  bool verbose = false;
};

struct DriverStats {
  int64_t revolutions = 0;
  int64_t sync_errors = 0;
  int64_t dropped_revolutions = 0;
  int64_t reconnects = 0;
};

enum class DriverExit { kStopped = 0, kHealthError = 3, kFatal = 1 };

// Runs until *stop becomes true (then STOP is sent and the motor stopped: DTR set, MOTOR_PWM 0) or the
// device reports a health error (motor stopped, kHealthError). publish gets one lidar_t per revolution;
// log gets the lines worth telling a person (each state change once).
DriverExit run_driver(const DriverOptions& opt, const std::atomic<bool>& stop,
                      const std::function<void(const lidar_t&)>& publish,
                      const std::function<void(const std::string&)>& log, DriverStats* stats = nullptr);
// The same over a given link (a scripted one in tests; run_driver above uses a SerialPort).
DriverExit run_driver(const DriverOptions& opt, SerialLink& port, const std::atomic<bool>& stop,
                      const std::function<void(const lidar_t&)>& publish,
                      const std::function<void(const std::string&)>& log, DriverStats* stats = nullptr);

}  // namespace botlab::rplidar
