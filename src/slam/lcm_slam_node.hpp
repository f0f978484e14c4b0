#pragma once
// The live adapter: feeds a SlamSystem from LCM subscriptions (LIDAR, the pose channel, ODOMETRY)
// and publishes its outputs on the same LCM URL. SIGINT / SIGTERM end the run: the last scans are
// flushed, the final map published, and with --out the same files as the offline run are written.
#include <string>

#include "slam/slam_outputs.hpp"
#include "slam/slam_system.hpp"

namespace botlab {

// How the live node keeps up. Every message is taken off the socket as soon as it arrives (odometry and
// poses go straight to the system, which is cheap), so none is lost to a full receive buffer while a scan
// is processed; scans queue, and when several wait only the newest is processed: the older ones are
// dropped (counted, SlamSystem::on_scan_dropped). Each scan is still paired with the odometry of its own
// time (the pose buffer), so a slow machine processes fewer scans, not worse ones.
struct SlamLiveOptions {
  // Test and benchmark aid: spend this long (busy, on the CPU) after each processed scan, as a slower
  // machine would. 0 = off.
  double busy_ms_per_scan = 0.0;
  int max_drain_messages = 10000;  // messages taken off the socket between two scans, at most
};

// Returns the process exit code (0 after a signal, 1 when LCM cannot be set up).
int run_slam_live(const std::string& lcm_url, const SlamRunOptions& options, SlamParams params,
                  const SlamLiveOptions& live = {});

}  // namespace botlab
