#pragma once
// The live adapter: feeds a SlamSystem from LCM subscriptions (LIDAR, the pose channel, ODOMETRY)
// and publishes its outputs on the same LCM URL. SIGINT / SIGTERM end the run: the last scans are
// flushed, the final map published, and with --out the same files as the offline run are written.
#include <string>

#include "slam/slam_outputs.hpp"
#include "slam/slam_system.hpp"

namespace botlab {

// Returns the process exit code (0 after a signal, 1 when LCM cannot be set up).
int run_slam_live(const std::string& lcm_url, const SlamRunOptions& options, SlamParams params);

}  // namespace botlab
