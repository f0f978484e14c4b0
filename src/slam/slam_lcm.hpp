#pragma once
// SlamSystem on LCM messages: the adapters' side of the conversion (slam_main offline and live, and the
// in-process users that feed it messages as slam_main receives them). Inputs: lidar_t, pose_xyt_t and
// odometry_t become the plain values SlamSystem takes; outputs: the pose, map and particles it emits
// become pose_xyt_t, occupancy_grid_t and particles_t.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/occupancy_grid_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/particles_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_convert.hpp"
#include "slam/particle_filter.hpp"
#include "slam/slam_system.hpp"

namespace botlab {

void feed_lidar(SlamSystem& system, const lidar_t& msg, int64_t event_utime);
// A scan the live adapter could not process (SlamSystem::on_scan_dropped).
void feed_lidar_dropped(SlamSystem& system, const lidar_t& msg, int64_t event_utime);
void feed_pose(SlamSystem& system, const pose_xyt_t& msg, int64_t event_utime);
void feed_odometry(SlamSystem& system, const odometry_t& msg, int64_t event_utime);

particles_t particles_to_msg(const std::vector<Particle>& particles, int64_t utime);

// SlamOutputs as messages (unset = dropped).
struct SlamMessageOutputs {
  std::function<void(const pose_xyt_t&, int64_t event_utime)> pose;
  std::function<void(const occupancy_grid_t&, int64_t event_utime)> map;
  std::function<void(const particles_t&, int64_t event_utime)> particles;
  std::function<void(const std::string&)> warning;
};
// Outputs that convert each output once and hand the message on.
SlamOutputs message_outputs(SlamMessageOutputs sinks);

}  // namespace botlab
