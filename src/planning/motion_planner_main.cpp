// motion_planner: plans A* paths on SLAM_MAP from SLAM_POSE to goals and publishes CONTROLLER_PATH.
//   motion_planner [--goal X Y [THETA]] [--once] [--timeout S] [--config FILE] [--lcm-url URL] [channels]
//   motion_planner --publish-goal --goal X Y [THETA]    (sends a goal to a running planner and exits)
//   motion_planner --explore [--exit-when-done] ...      (frontier exploration, lcm_exploration_node.hpp)
// The planner's knobs (robot radius, obstacle cost, ...) are in its configuration file (--print-config).
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/channels.hpp"
#include "common/config_file.hpp"
#include "common/lcm_url.hpp"
#include "planning/lcm_exploration_node.hpp"
#include "planning/lcm_motion_planner.hpp"

int main(int argc, char** argv) {
  using namespace botlab;
  CLI::App app{"A* motion planner: SLAM_MAP + SLAM_POSE + goals -> CONTROLLER_PATH"};
  std::string url_flag;
  MotionPlannerRunOptions opt;
  MotionPlannerParams params;
  ExplorationRunOptions xopt;
  ExploreSettings xs = default_explore_settings();
  ParamSchema schema = motion_planner_param_schema(&params);
  schema.add("exploration.no_progress_timeout_s", &xs.exploration.no_progress_timeout_s,
             "--explore: FAILED after this long without progress, s", positive());
  ConfigFlags config;
  std::vector<double> goal;
  bool send_goal = false;
  add_lcm_url_flag(app, url_flag);
  add_channel_flags(app, opt.channels);
  config.add_to(app);
  app.add_option("--goal", goal, "goal X Y [THETA] (metres, radians), planned once a map and a pose arrive")
      ->expected(2, 3);
  app.add_flag("--publish-goal", send_goal, "publish --goal on the goal channel for a running planner and exit");
  app.add_flag("--once", opt.once, "exit after publishing the first path");
  app.add_option("--timeout", opt.timeout_s, "exit after this many seconds (0 = never)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_flag("-q,--quiet", opt.quiet, "no progress messages");
  bool explore = false;
  app.add_flag("--explore", explore, "frontier exploration: publish EXPLORATION_STATUS and CONTROLLER_PATH until home")
      ->group("Exploration");
  app.add_flag("--exit-when-done", xopt.exit_when_done, "--explore: exit after COMPLETE (0) or FAILED (3)")->group("Exploration");
  app.add_option("--team-number", xopt.team_number, "--explore: exploration_status_t.team_number")->group("Exploration");
  CLI11_PARSE(app, argc, argv);
  if (const auto status = config.exit_status(schema, "motion_planner")) return *status;
  if (explore) {
    // Exploration plans with the same A* settings; its frontier goals use the same robot radius.
    xs.planner = params;
    xs.exploration.frontiers.robot_radius_m = params.astar.robot_radius_m;
    xopt.channels = opt.channels;
    xopt.timeout_s = opt.timeout_s;
    xopt.quiet = opt.quiet;
    return run_exploration_live(resolve_lcm_url(url_flag), xopt, xs);
  }

  if (!goal.empty()) opt.goal = Pose2D{goal[0], goal[1], goal.size() > 2 ? goal[2] : 0.0};
  // A goal without THETA: the path ends with the heading of its last segment.
  if (!goal.empty() && goal.size() == 2) params.use_goal_heading = false;
  const std::string url = resolve_lcm_url(url_flag);
  if (send_goal) {
    if (!opt.goal) {
      std::cerr << "motion_planner: --publish-goal needs --goal X Y [THETA]\n";
      return 1;
    }
    return publish_goal(url, opt.channels, *opt.goal);
  }
  return run_motion_planner_live(url, opt, params);
}
