// explore_bench: the closed exploration loop in one process on simulated time (explore_loop.hpp).
//   explore_bench WORLD [--json OUT] [--out DIR] [--seed N] [--slam full|truth] [--max-time S]
//                 [--odometry-error-scale K] [--num-particles N] [--events] [--config FILE] [--set KEY=VALUE]
// The parts' knobs (simulator, SLAM, planner, controller) are in the configuration file (--print-config,
// config/explore_bench.yaml), the same keys as mbot_sim's, slam_main's, motion_planner's and motion_controller's.
// WORLD: a .world file or any .map (occupied cells are walls); the robot starts at (0,0,0).
// --out DIR keeps DIR/map.map, DIR/trajectory.tum (SLAM), DIR/truth.tum and DIR/run.log (LCM log).
// Exit code: 0 when the run meets the targets, 1 when not, 2 on bad input.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/atomic_file.hpp"
#include "common/config_file.hpp"
#include "common/progress_bar.hpp"
#include "common/tum.hpp"
#include "explore/explore_log.hpp"
#include "explore/explore_loop.hpp"
#include "explore/explore_report.hpp"
#include "sim/world.hpp"
#include "slam/map_file.hpp"

int main(int argc, char** argv) {
  using namespace botlab;
  CLI::App app{"In-process exploration benchmark: simulator + SLAM + exploration + controller on simulated time"};
  std::string world_path, json_path, out_dir, slam_mode = "full";
  uint32_t seed = 1;
  double odo_scale = 1.0;
  bool events = false, quiet = false, fixed_map = false;
  ExploreLoopParams p;
  // The knobs of every part (sim.*, slam.*, planner.*, controller.*): --config FILE (YAML), --set KEY=VALUE.
  ParamSchema schema;
  schema.add_all("sim", sim_param_schema(&p.sim));
  schema.add_all("slam", slam_param_schema(&p.slam));
  // A* and the frontier goals use one robot radius (planner.astar.robot_radius_m).
  schema.add_all("planner", motion_planner_param_schema(&p.explore.planner));
  schema.add("exploration.no_progress_timeout_s", &p.explore.exploration.no_progress_timeout_s,
             "FAILED after this long without progress, s", positive());
  schema.add_all("controller", controller_param_schema(&p.controller));
  schema.add("loop.control_rate_hz", &p.control_rate_hz, "motion controller rate, Hz", positive())
      .add("loop.map_refeed_s", &p.map_refeed_s,
           "no new map for this long: exploration re-examines the last one (as motion_planner --explore), s",
           positive())
      .add("loop.tail_s", &p.tail_s, "simulate this long after COMPLETE or FAILED (the robot settles), s",
           non_negative());
  ConfigFlags config;
  config.add_to(app);
  app.add_option("world", world_path, "a .world file or a .map (occupied cells are walls)")->check(CLI::ExistingFile);
  app.add_option("--json", json_path, "write the result as JSON here");
  app.add_option("--out", out_dir, "keep map.map, trajectory.tum, truth.tum and run.log in this directory");
  app.add_option("--seed", seed, "seed of the simulator and of SLAM's particle filter")->capture_default_str();
  app.add_option("--slam", slam_mode, "full: SLAM from LIDAR + ODOMETRY; truth: mapping from the true poses")
      ->capture_default_str()->check(CLI::IsMember({"full", "truth"}));
  app.add_option("--max-time", p.max_sim_s, "give up after this many simulated seconds")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--odometry-error-scale", odo_scale,
                 "scale the simulator's systematic odometry error (0 = perfect, 1 = default)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--num-particles", p.slam.pf.num_particles, "SLAM particles")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--fixed-map", fixed_map, "SLAM's map fixed to the world's grid (clipped) instead of growing");
  app.add_flag("--events", events, "print the exploration's events");
  app.add_flag("-q,--quiet", quiet, "print only the result line (no progress)");
  CLI11_PARSE(app, argc, argv);
  if (const auto status = config.exit_status(schema, "explore_bench")) return *status;
  if (world_path.empty()) {
    std::cerr << "explore_bench: a WORLD file is required (see --help)\n";
    return 2;
  }
  p.explore.exploration.frontiers.robot_radius_m = p.explore.planner.astar.robot_radius_m;
  p.sim.seed = seed;
  p.slam.pf.seed = seed;
  scale_odometry_error(&p.sim.odometry, odo_scale);
  p.slam_mode = slam_mode == "full" ? ExploreSlamMode::kFull : ExploreSlamMode::kTruth;
  World world;
  try {
    world = load_world(world_path);
    if (fixed_map) {
      p.slam.map_grows = false;
      p.slam.map_geometry = world.ground_truth().geometry();
    }
  } catch (const std::exception& e) {
    std::cerr << "explore_bench: " << e.what() << "\n";
    return 2;
  }
  const std::string name = std::filesystem::path(world_path).stem().string();
  ExploreLogRecorder recorder;
  ExploreResult r;
  nlohmann::json loop_stats;
  const auto w0 = std::chrono::steady_clock::now();
  try {
    ExploreTaps taps = out_dir.empty() ? ExploreTaps{} : recorder.taps();
    ProgressBar progress(!quiet);
    taps.progress = [&progress](double sim_s, const std::string& state, int scans) {
      char line[160];
      std::snprintf(line, sizeof line, "explore_bench: %.0f s simulated, %d scans, %s", sim_s, scans, state.c_str());
      progress.status(line);
    };
    ExploreLoop loop(std::move(world), p, taps);
    r = loop.run();
    progress.done();
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    if (loop.slam().loop_closure_ran()) {
      const SlamStats& st = loop.slam().stats();
      loop_stats = {{"nodes", st.graph_nodes}, {"loop_attempts", st.loop_attempts}, {"loop_closures", st.loop_closures},
                    {"optimizations", st.optimizations}, {"local_matches_rejected", st.local_matches_rejected},
                    {"max_correction_m", st.max_correction_m}};
    }
    if (!out_dir.empty()) {
      std::filesystem::create_directories(out_dir);
      save_map(out_dir + "/map.map", loop.map());
      write_tum(out_dir + "/trajectory.tum", loop.slam_trajectory());
      if (loop.slam().loop_closure_ran())
        write_tum(out_dir + "/trajectory_optimized.tum", loop.slam().optimized_trajectory());
      write_tum(out_dir + "/truth.tum", loop.true_trajectory());
      recorder.save(out_dir + "/run.log");
    }
  } catch (const std::exception& e) {
    std::cerr << "explore_bench: " << e.what() << "\n";
    return 2;
  }
  if (events)
    for (const auto& e : r.events) std::cout << "  " << e << "\n";
  nlohmann::json j = result_to_json(r);
  j["world"] = world_path;
  j["slam"] = slam_mode;
  j["seed"] = seed;
  if (!loop_stats.is_null()) j["loop_closure"] = loop_stats;
  j["odometry_error_scale"] = odo_scale;
  if (!json_path.empty()) {
    try {
      write_file_atomic(json_path, j.dump(2) + "\n");  // whole or not at all, checked
    } catch (const std::exception& e) {
      std::cerr << "explore_bench: " << e.what() << "\n";
      return 2;
    }
  }
  if (quiet) {
    std::printf("%s %s time %.1f s coverage %.3f correlation %.3f (%.3f) home %.3f m collisions %d\n", name.c_str(),
                r.completed ? "COMPLETE" : r.final_state.c_str(), r.exploration_time_s, r.coverage, r.correlation,
                r.correlation_reachable, r.final_distance_m, r.collisions);
  } else {
    std::cout << result_to_text(name + " (" + slam_mode + " SLAM, seed " + std::to_string(seed) + ")", r);
  }
  return meets_targets(r) ? 0 : 1;
}
