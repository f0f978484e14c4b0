#pragma once
// `motion_planner --explore`: the exploration state machine (exploration.hpp) wired to LCM.
// SLAM_MAP + SLAM_POSE in; EXPLORATION_STATUS (exploration_status_t) and CONTROLLER_PATH (robot_path_t) out.
// Planning is A* through MotionPlanner::plan_on on the latest map. The state machine runs on message time
// (the utimes SLAM stamps), so a simulator running faster than real time keeps the timeouts in simulated
// seconds. Before the first message the status INITIALIZING is published on the wall clock.
// Restart-safe: a restarted planner starts INITIALIZING, takes the next full SLAM_MAP and pose and goes on
// exploring from the current map (home stays at the start pose, (0,0,0)).
#include <string>

#include "common/channels.hpp"
#include "planning/exploration_defaults.hpp"

namespace botlab {

struct ExplorationRunOptions {
  ChannelNames channels;
  double timeout_s = 0.0;        // exit after this many wall-clock seconds (0 = run until SIGINT / SIGTERM)
  bool exit_when_done = false;   // exit after COMPLETED or FAILED (having repeated the status for linger_s)
  double linger_s = 1.0;         // keep publishing the final status this long before exiting
  double idle_status_hz = 2.0;   // status rate while no message arrives (INITIALIZING, or finished)
  int team_number = 0;
  double map_refeed_s = 1.0;     // no new SLAM_MAP for this long (message time): the last map is re-examined
  bool quiet = false;
};

// Runs until stopped. Exit code: 0 = stopped, or COMPLETE with exit_when_done; 3 = FAILED (exit_when_done);
// 1 = LCM failure; 4 = timeout before the exploration finished.
int run_exploration_live(const std::string& lcm_url, const ExplorationRunOptions& opt, const ExploreSettings& settings);

}  // namespace botlab
