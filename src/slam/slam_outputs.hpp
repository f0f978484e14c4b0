#pragma once
// What a slam_main run writes to its --out directory (both the offline and the live adapter):
// map.map, map.png, map.pgm + map.yaml (ROS map_server), summary.json; slam.log is recorded while it
// runs (an LCM log of everything published, stamped with the input's event times). A run first removes
// the previous run's files; each file appears whole or not at all, and summary.json, written last,
// lists the set: a directory without summary.json holds no complete run.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/channels.hpp"
#include "common/lcm_log.hpp"
#include "slam/slam_lcm.hpp"
#include "slam/slam_system.hpp"

namespace botlab {

// The options the two adapters share.
struct SlamRunOptions {
  ChannelNames channels;
  std::string pose_channel;  // mapping-only pose input; empty = channels.slam_pose
  std::string out_dir;       // empty: write nothing
  bool progress = true;      // a progress bar on stderr when it is a terminal (offline)
  bool quiet = false;        // no warnings or final line on stderr
  int64_t max_scans = 0;     // offline: read only the first this many scans (0: all)
  const std::string& input_pose_channel() const { return pose_channel.empty() ? channels.slam_pose : pose_channel; }
};

// Creates the directory and removes the files of a previous run in it (summary.json first) and the
// temporaries killed runs left. Throws std::runtime_error naming the path on failure.
void prepare_output_dir(const std::string& out_dir);

// prepare_output_dir(), then opens DIR/slam.log: recorded to a temporary beside it, renamed to slam.log
// when the writer is closed (common/lcm_log.hpp, LogWriteMode::kAtomic).
std::unique_ptr<LogWriter> open_slam_log(const std::string& out_dir);

// Outputs that record to `log` (may be null) and then call `also` (may be empty), on the configured channels
// (each output converted to its message once, slam_lcm.hpp).
SlamOutputs recording_outputs(const SlamRunOptions& opt, LogWriter* log, SlamMessageOutputs also = {});

// The parameters and counters of a run as JSON (the caller adds timing and input fields).
nlohmann::json slam_summary(const SlamSystem& system);

// Writes map.map, map.png, map.pgm, map.yaml and, last, summary.json into out_dir, each atomically
// (common/atomic_file.hpp); summary["run"] stamps the set: the finish time and every file's size.
// Close slam.log first, so that it is part of the set.
void write_slam_outputs(const std::string& out_dir, const SlamSystem& system, const nlohmann::json& summary);

// Localization and full SLAM: the pose error of the trajectory (system.trajectory(), poses at the scans'
// end times) against `truth` (TRUE_POSE; may be empty) as summary["error"] (slam/trajectory_metrics.hpp),
// the filter's quality as summary["filter"]; with an out_dir also DIR/trajectory.tum and DIR/truth.tum.
// Full SLAM with loop closure: also DIR/trajectory_optimized.tum (the final optimised graph's poses) and
// its error as summary["error_optimized"].
void add_trajectory_results(const std::string& out_dir, const SlamSystem& system, const std::vector<TimedPose>& truth,
                            nlohmann::json* summary);

// Mapping-only must not echo its own pose input onto SLAM_POSE (a live loop would feed on itself).
void configure_pose_echo(const SlamRunOptions& opt, SlamParams* params);

}  // namespace botlab
