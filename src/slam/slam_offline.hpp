#pragma once
// The offline adapter: feeds a SlamSystem from an LCM log file as fast as the machine allows (LCM's
// log file API through LogReader), records what it publishes to DIR/slam.log and writes the maps and
// DIR/summary.json at the end (slam_outputs.hpp).
#include <signal.h>

#include <string>

#include <nlohmann/json.hpp>

#include "slam/slam_outputs.hpp"
#include "slam/slam_system.hpp"

namespace botlab {

struct OfflineResult {
  SlamStats stats;
  OccupancyGrid map;
  nlohmann::json summary;  // what summary.json holds
};

// While one lives, SIGINT and SIGTERM are recorded instead of ending the process: an offline run then
// stops reading, finishes and writes what it has, like a live run (the previous handlers come back
// when it is destroyed). run_slam_offline makes one; slam_main makes one before its first pass over the
// log too, so that an early Ctrl-C is handled the same way.
class OfflineStopSignals {
 public:
  OfflineStopSignals();
  ~OfflineStopSignals();
  OfflineStopSignals(const OfflineStopSignals&) = delete;
  OfflineStopSignals& operator=(const OfflineStopSignals&) = delete;
  // The signal received (0: none yet).
  static int caught();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// Throws std::runtime_error (naming the file) when the log cannot be read or the outputs written.
// Stopped by SIGINT / SIGTERM (OfflineStopSignals), it writes the outputs for the part read.
OfflineResult run_slam_offline(const std::string& log_path, const SlamRunOptions& options, SlamParams params);

}  // namespace botlab
