#pragma once
// The offline adapter: feeds a SlamSystem from an LCM log file as fast as the machine allows (LCM's
// log file API through LogReader), records what it publishes to DIR/slam.log and writes the maps and
// DIR/summary.json at the end (slam_outputs.hpp).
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

// Throws std::runtime_error (naming the file) when the log cannot be read or the outputs written.
OfflineResult run_slam_offline(const std::string& log_path, const SlamRunOptions& options, SlamParams params);

}  // namespace botlab
