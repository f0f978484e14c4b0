// explore_bench: the closed exploration loop in one process on simulated time (explore_loop.hpp).
//   explore_bench WORLD [--json OUT] [--out DIR] [--seed N] [--slam full|truth] [--max-time S]
//                 [--odometry-error-scale K] [--particles N] [--events]
// WORLD: a .world file or any .map (occupied cells are walls); the robot starts at (0,0,0).
// --out DIR keeps DIR/map.map, DIR/trajectory.tum (SLAM), DIR/truth.tum and DIR/run.log (LCM log).
// Exit code: 0 when the run meets the targets, 1 when not, 2 on bad input.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/atomic_file.hpp"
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
  int particles = 0;
  bool events = false, quiet = false;
  ExploreLoopParams p;
  app.add_option("world", world_path, "a .world file or a .map (occupied cells are walls)")->required()
      ->check(CLI::ExistingFile);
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
  app.add_option("--slip-sigma", p.sim.odometry.slip_sigma, "random wheel slip (stationary std. dev.)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--particles", particles, "SLAM particles (default: SlamParams' default)")->check(CLI::PositiveNumber);
  double radius = kExploreRobotRadiusM;
  app.add_option("--robot-radius", radius, "A* and frontier-goal robot radius (m)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  // SLAM settings for studies (the same flags as slam_main; defaults are SlamParams').
  const std::string slam_group = "SLAM (studies; defaults are the shipped settings)";
  ParticleFilterParams& pf = p.slam.pf;
  app.add_flag("--refine,!--no-refine", p.slam.slam_refine, "full SLAM: scan-to-map refinement of the estimate")
      ->group(slam_group);
  app.add_option("--alpha1", pf.action.alpha1, "action model: rotation noise from rotation")->capture_default_str()
      ->group(slam_group);
  app.add_option("--alpha2", pf.action.alpha2, "action model: rotation noise from translation")
      ->capture_default_str()->group(slam_group);
  app.add_option("--alpha3", pf.action.alpha3, "action model: translation noise from translation")
      ->capture_default_str()->group(slam_group);
  app.add_option("--alpha4", pf.action.alpha4, "action model: translation noise from rotation")
      ->capture_default_str()->group(slam_group);
  app.add_option("--likelihood-scale", pf.log_likelihood_scale, "temper the scan log-likelihood by this factor")
      ->capture_default_str()->group(slam_group);
  app.add_option("--sigma-hit", pf.sensor.sigma_hit_m, "sensor model: hit spread, metres")->capture_default_str()
      ->group(slam_group);
  app.add_option("--map-max-range", p.slam.mapping.max_range_m, "mapping: beams are used up to this range, metres")
      ->capture_default_str()->check(CLI::PositiveNumber)->group(slam_group);
  bool fixed_map = false;
  app.add_flag("--fixed-map", fixed_map, "SLAM's map fixed to the world's grid (clipped) instead of growing")
      ->group(slam_group);
  app.add_flag("--ml-estimate,!--no-ml-estimate", p.slam.slam_ml_estimate,
               "full SLAM: the estimate is the scan's most likely pose near the filter's")
      ->capture_default_str()->group(slam_group);
  app.add_flag("--loop-closure,!--no-loop-closure", p.slam.slam_loop_closure,
               "full SLAM: pose graph with loop closures, the map rebuilt at the optimised poses")
      ->capture_default_str()->group(slam_group);
  std::string loop_edges = slam_loop_edges_name(p.slam.slam_loop_edges);
  app.add_option("--loop-edges", loop_edges, "loop closure: consecutive edges from 'match' or 'filter'")
      ->capture_default_str()->check(CLI::IsMember({"match", "filter"}))->group(slam_group);
  app.add_option("--loop-submap-nodes", p.slam.slam_loop.submap_nodes, "loop closure: nodes per submap")
      ->capture_default_str()->check(CLI::PositiveNumber)->group(slam_group);
  app.add_option("--loop-min-score", p.slam.slam_loop.loop_min_score, "loop closure: acceptance score")
      ->capture_default_str()->group(slam_group);
  app.add_option("--loop-window", p.slam.slam_loop.loop_match.window_xy_m, "loop closure: search window, +- m")
      ->capture_default_str()->group(slam_group);
  app.add_option("--loop-edge-sigma", p.slam.slam_loop_match_sigma_xy_m,
                 "loop closure: consecutive-edge std. dev., m")->capture_default_str()->group(slam_group);
  app.add_option("--loop-edge-sigma-theta", p.slam.slam_loop_match_sigma_theta_rad,
                 "loop closure: consecutive-edge std. dev., rad")->capture_default_str()->group(slam_group);
  app.add_option("--loop-sigma", p.slam.slam_loop.loop_sigma_xy_m, "loop closure: loop-edge std. dev., m")
      ->capture_default_str()->group(slam_group);
  app.add_option("--loop-sigma-theta", p.slam.slam_loop.loop_sigma_theta_rad, "loop closure: loop-edge std. dev., rad")
      ->capture_default_str()->group(slam_group);
  app.add_option("--loop-skip-recent", p.slam.slam_loop.loop_skip_recent_submaps,
                 "loop closure: the newest submaps are not candidates")->capture_default_str()->group(slam_group);
  app.add_option("--loop-slide-drop", p.slam.slam_loop.loop_min_slide_drop,
                 "loop closure: reject matches whose score drops less than this 10 cm off")->capture_default_str()->group(slam_group);
  app.add_flag("--loop-loosen-snaps,!--no-loop-loosen-snaps", p.slam.slam_loop_loosen_snaps,
               "loop closure: filter edges as loose as their disagreement with odometry")->capture_default_str()->group(slam_group);
  app.add_option("--loop-local-prior", p.slam.slam_loop_local_match.prior_sigma_xy_m,
                 "loop closure: motion prior of the local match, m (0: none)")->capture_default_str()->group(slam_group);
  app.add_flag("--loop-live,!--no-loop-live", p.slam.slam_loop_live_correction,
               "loop closure: optimisations move the filter and rebuild the map (else only the optimised trajectory)")
      ->capture_default_str()->group(slam_group);
  app.add_option("--loop-every", p.slam.slam_loop.loop_every_nodes, "loop closure: search from every n-th node")
      ->capture_default_str()->check(CLI::PositiveNumber)->group(slam_group);
  app.add_option("--max-turn-rate", p.controller.max_w, "controller: turn rate limit, rad/s")->capture_default_str()
      ->check(CLI::PositiveNumber);
  double prune_clearance = -1.0;
  app.add_option("--prune-clearance", prune_clearance,
                 "planner: pruned segments keep this from walls, m (default: robot radius + kExplorePruneMarginM)");
  app.add_flag("--events", events, "print the exploration's events");
  app.add_flag("-q,--quiet", quiet, "print only the result line");
  CLI11_PARSE(app, argc, argv);
  p.slam.slam_loop_edges = loop_edges == "filter" ? SlamLoopEdges::kFilterDelta : SlamLoopEdges::kLocalMatch;

  p.explore = default_explore_settings(radius);
  if (prune_clearance >= 0.0) p.explore.planner.prune_clearance_m = prune_clearance;
  p.sim.seed = seed;
  p.slam.pf.seed = seed;
  if (particles > 0) p.slam.pf.num_particles = particles;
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
    ExploreLoop loop(std::move(world), p, out_dir.empty() ? ExploreTaps{} : recorder.taps());
    r = loop.run();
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
