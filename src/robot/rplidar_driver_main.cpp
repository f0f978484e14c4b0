// rplidar_driver: reads a Slamtec RPLIDAR (A1/A2) on a serial port and publishes one lidar_t per
// revolution on LIDAR. See robot/rplidar_driver.hpp for the session logic, robot/rplidar_protocol.hpp
// for the protocol, and the README's Mbot section for the time stamps.
#include <csignal>
#include <cstdio>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "common/channels.hpp"
#include "common/lcm_url.hpp"
#include "robot/rplidar_driver.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_driver_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace botlab;
  using namespace botlab::rplidar;
  CLI::App app{"rplidar_driver: Slamtec RPLIDAR (A1/A2) serial driver; publishes one lidar_t per revolution "
               "(thetas clockwise in radians, ranges in metres, 0 = no return, times = each beam's arrival, "
               "utime = the revolution's first beam)"};
  DriverOptions opt;
  std::string url, channel = "LIDAR", mode = "auto";
  add_lcm_url_flag(app, url);
  app.add_option("--port", opt.port, "serial device of the lidar (a path that may come and go: reopened with back-off)")
      ->capture_default_str();
  app.add_option("--baud", opt.baud, "line rate (115200 for the A1 and the A2M4-M6; only rates termios knows, so not the A2M8's 256000)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--mode", mode,
                 "scan = standard SCAN (2 kHz on the A1, 0.25 mm ranges); express = EXPRESS_SCAN capsules "
                 "(4 kHz, 1 mm ranges); auto = express when the firmware has it (A1 >= 1.17, A2)")
      ->capture_default_str()->check(CLI::IsMember({"scan", "express", "auto"}));
  app.add_option("--lidar-channel", channel, "lidar_t channel to publish on")->capture_default_str();
  app.add_option("--data-timeout", opt.data_timeout_s, "seconds without scan bytes before the device counts as lost")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--reconnect-max", opt.reconnect_max_s, "longest wait between attempts to reopen the port, s")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_flag("--verbose,-v", opt.verbose, "say more (device info on every reconnection)");
  bool quiet = false;
  app.add_flag("--quiet,-q", quiet, "say nothing while it runs; the exit line only when the driver fails");
  CLI11_PARSE(app, argc, argv);
  opt.mode = mode == "scan" ? ScanMode::kScan : mode == "express" ? ScanMode::kExpress : ScanMode::kAuto;

  lcm::LCM lcm(resolve_lcm_url(url));
  if (!lcm.good()) {
    std::fprintf(stderr, "rplidar_driver: cannot open LCM (%s)\n", resolve_lcm_url(url).c_str());
    return 1;
  }
  std::signal(SIGINT, on_driver_signal);
  std::signal(SIGTERM, on_driver_signal);
  auto log = [quiet](const std::string& line) {
    if (quiet) return;
    std::fprintf(stderr, "rplidar_driver: %s\n", line.c_str());
    std::fflush(stderr);
  };
  DriverStats stats;
  const DriverExit r = run_driver(opt, g_stop, [&](const lidar_t& m) { lcm.publish(channel, &m); }, log, &stats);
  if (quiet && r == DriverExit::kStopped) return static_cast<int>(r);
  std::fprintf(stderr,
               "rplidar_driver: %s: %lld revolutions published on %s, %lld dropped, %lld sync errors, "
               "%lld reconnections\n",
               r == DriverExit::kStopped ? "stopped, motor off" : r == DriverExit::kHealthError ? "health error" : "failed",
               static_cast<long long>(stats.revolutions), channel.c_str(),
               static_cast<long long>(stats.dropped_revolutions), static_cast<long long>(stats.sync_errors),
               static_cast<long long>(stats.reconnects));
  return static_cast<int>(r);
}
