#pragma once
// The motion planner's LCM wiring: SLAM_MAP + SLAM_POSE + goals (pose_xyt_t on the goal channel) in,
// CONTROLLER_PATH (robot_path_t) out. The logic is in motion_planner.hpp.
#include <optional>
#include <string>

#include "common/channels.hpp"
#include "common/pose.hpp"
#include "planning/motion_planner.hpp"

namespace botlab {

struct MotionPlannerRunOptions {
  ChannelNames channels;
  std::optional<Pose2D> goal;  // a goal given on the command line, planned once a map and a pose arrive
  bool once = false;           // exit after publishing the first path
  double timeout_s = 0.0;      // exit after this long (0 = run until SIGINT / SIGTERM)
  bool quiet = false;
};

// Runs until stopped. Returns the process exit code (0, or 1 when LCM fails; 2 when --once timed out).
int run_motion_planner_live(const std::string& lcm_url, const MotionPlannerRunOptions& opt,
                            const MotionPlannerParams& params);

// Publishes one goal on the goal channel (motion_planner --publish-goal). Returns 0 on success.
int publish_goal(const std::string& lcm_url, const ChannelNames& channels, const Pose2D& goal);

}  // namespace botlab
