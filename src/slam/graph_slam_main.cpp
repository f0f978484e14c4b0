// graph_slam --log IN.log --out DIR: graph SLAM (slam/graph_slam.hpp) over a whole log's LIDAR and
// ODOMETRY; writes DIR/trajectory.tum (one pose per LIDAR utime), DIR/truth.tum (TRUE_POSE, when the
// log has it), DIR/map.map and DIR/map.png, and prints the node, loop-closure and timing figures (also
// DIR/stats.json and DIR/summary.json), so `slam_eval DIR --log IN.log` scores it like a slam_main run.
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/atomic_file.hpp"
#include "common/angles.hpp"
#include "common/channels.hpp"
#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "common/pose_buffer.hpp"
#include "common/tum.hpp"
#include "slam/graph_slam.hpp"
#include "slam/map_export.hpp"
#include "slam/map_file.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Graph SLAM (scan matching + pose graph + loop closing) over an LCM log"};
  std::string log_path, out_dir;
  botlab::ChannelNames ch;
  botlab::GraphSlamParams p;
  botlab::ScanImportParams import;
  import.max_range_m = 50.0;
  int max_scans = 0;
  bool no_loops = false, no_every = false;
  app.add_option("--log", log_path, "LCM log with LIDAR and ODOMETRY")->required();
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--max-scans", max_scans, "stop after this many scans (0: all)");
  app.add_flag("--no-loop-closing", no_loops, "scan-matching odometry only");
  app.add_option("--node-distance", p.node_min_distance_m, "new node after this much motion (m)")->capture_default_str();
  app.add_option("--beam-stride", p.match_beam_stride, "use every n-th beam for matching")->capture_default_str();
  app.add_option("--max-range", p.max_range_m, "beams used up to this range (m)")->capture_default_str();
  app.add_option("--loop-min-score", p.loop.loop_min_score, "loop closure acceptance score")->capture_default_str();
  app.add_option("--loop-radius", p.loop.loop_search_radius_m, "loop closure search radius (m)")->capture_default_str();
  app.add_option("--loop-every", p.loop.loop_every_nodes, "try loop closures every n-th node")->capture_default_str();
  app.add_option("--optimize-every", p.loop.optimize_every_closures, "optimise after this many closures")
      ->capture_default_str();
  app.add_option("--huber", p.loop.optimizer.huber_delta, "Huber kernel width of loop edges (sigmas)")->capture_default_str();
  app.add_flag("--no-match-every-scan", no_every, "scans between nodes take odometry, not a local match");
  double wide_xy = p.local_wide_match.window_xy_m, wide_theta_deg = botlab::rad2deg(p.local_wide_match.window_theta_rad);
  app.add_option("--local-accept-score", p.local_accept_score,
                 "narrow local matches scoring below this also try the wide search (0: never)")->capture_default_str();
  double prior_theta_deg = botlab::rad2deg(p.local_wide_match.prior_sigma_theta_rad);
  app.add_option("--prior-sigma-xy", p.local_wide_match.prior_sigma_xy_m,
                 "motion prior of the fallback matches, m (0: none)")->capture_default_str();
  app.add_option("--prior-sigma-theta-deg", prior_theta_deg,
                 "motion prior of the fallback matches, degrees (0: none)")->capture_default_str();
  app.add_option("--wide-xy", wide_xy, "wide local search window, +- m")->capture_default_str();
  app.add_option("--wide-theta-deg", wide_theta_deg, "wide local search window, +- degrees")->capture_default_str();
  app.add_option("--local-map-nodes", p.local_map_nodes, "nodes in the rolling local map")->capture_default_str();
  app.add_option("--submap-nodes", p.loop.submap_nodes, "nodes per loop-closing submap")->capture_default_str();
  app.add_option("--cell", p.map_meters_per_cell, "final map cell size (m)")->capture_default_str();
  botlab::add_channel_flags(app, ch);
  CLI11_PARSE(app, argc, argv);
  p.local_wide_match.window_xy_m = wide_xy;
  p.local_wide_match.prior_sigma_theta_rad = botlab::deg2rad(prior_theta_deg);
  p.local_wide_match.window_theta_rad = botlab::deg2rad(wide_theta_deg);
  p.loop_closing = !no_loops;
  p.match_every_scan = !no_every;
  p.mapping.max_range_m = p.max_range_m;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    botlab::LogReader reader(log_path);
    botlab::PoseBufferParams bp;
    bp.capacity = 100000000;
    botlab::PoseBuffer odom(bp);
    std::vector<botlab::LaserScan> scans;
    int bad_scans = 0;
    std::vector<botlab::TimedPose> truth;  // TRUE_POSE when the log has it: DIR/truth.tum, as slam_main writes
    reader.on<pose_xyt_t>(ch.odometry, [&](const pose_xyt_t& m, int64_t) { odom.add(botlab::timed_pose_from_msg(m)); });
    reader.on<pose_xyt_t>(ch.true_pose, [&](const pose_xyt_t& m, int64_t) { truth.push_back(botlab::timed_pose_from_msg(m)); });
    reader.on<lidar_t>(ch.lidar, [&](const lidar_t& m, int64_t) {
      botlab::LaserScan s;
      std::string err;
      if (botlab::scan_from_msg(m, import, &s, &err)) scans.push_back(std::move(s));
      else ++bad_scans;
    });
    reader.run();
    if (scans.empty()) throw std::runtime_error(log_path + ": no scans on channel " + ch.lidar);
    if (odom.size() < 2) throw std::runtime_error(log_path + ": no odometry on channel " + ch.odometry +
                                                  " (graph_slam needs odometry for its match guesses)");
    const auto t1 = std::chrono::steady_clock::now();
    const std::clock_t c1 = std::clock();
    botlab::GraphSlam slam(p);
    int used = 0, no_odom = 0;
    for (const auto& s : scans) {
      if (max_scans > 0 && used >= max_scans) break;
      const auto a = odom.at(s.start_utime()), b = odom.at(s.end_utime());
      if (!a || !b) {
        ++no_odom;
        continue;
      }
      slam.add_scan(s, *a, *b);
      ++used;
    }
    slam.finish();
    const auto t2 = std::chrono::steady_clock::now();
    const double slam_cpu_s = static_cast<double>(std::clock() - c1) / CLOCKS_PER_SEC;
    std::filesystem::create_directories(out_dir);
    const auto traj = slam.trajectory();
    botlab::write_tum(out_dir + "/trajectory.tum", traj);
    if (!truth.empty()) botlab::write_tum(out_dir + "/truth.tum", truth);
    const auto grid = slam.build_map();
    botlab::save_map(out_dir + "/map.map", grid);
    botlab::save_map_png(out_dir + "/map.png", grid);
    const auto t3 = std::chrono::steady_clock::now();
    const double read_s = std::chrono::duration<double>(t1 - t0).count();
    const double slam_s = std::chrono::duration<double>(t2 - t1).count();
    const double map_s = std::chrono::duration<double>(t3 - t2).count();
    const double log_s = traj.size() > 1 ? (traj.back().utime - traj.front().utime) * 1e-6 : 0.0;
    const auto& st = slam.stats();
    nlohmann::json j = {{"scans", st.scans}, {"nodes", st.nodes}, {"bad_scans", bad_scans},
                        {"scans_without_odometry", no_odom}, {"local_matches_rejected", st.local_matches_rejected},
                        {"wide_searches", st.wide_searches}, {"wide_wins", st.wide_wins}, {"velocity_wins", st.velocity_wins},
                        {"loop_attempts", st.loop_attempts}, {"loop_closures", st.loop_closures},
                        {"optimizations", st.optimizations}, {"read_s", read_s}, {"slam_s", slam_s},
                        {"map_s", map_s}, {"slam_cpu_s", slam_cpu_s}, {"log_duration_s", log_s},
                        {"real_time_factor", slam_s > 0 ? log_s / slam_s : 0.0},
                        {"ms_per_scan", st.scans > 0 ? 1e3 * slam_s / st.scans : 0.0},
                        {"cpu_real_time_factor", slam_cpu_s > 0 ? log_s / slam_cpu_s : 0.0},
                        {"cpu_ms_per_scan", st.scans > 0 ? 1e3 * slam_cpu_s / st.scans : 0.0}};
    botlab::write_file_atomic(out_dir + "/stats.json", j.dump(2) + "\n");
    // Last: summary.json marks the directory's set of files complete.
    botlab::write_file_atomic(out_dir + "/summary.json",
                              nlohmann::json{{"mode", "graph_slam"}, {"graph_slam", j}}.dump(2) + "\n");
    std::cout << "graph_slam: " << st.scans << " scans, " << st.nodes << " nodes, " << st.loop_closures
              << " loop closures of " << st.loop_attempts << " attempts, " << st.optimizations
              << " optimisations, " << st.local_matches_rejected << " local matches rejected, " << st.wide_searches
              << " wide searches (" << st.wide_wins << " better), " << st.velocity_wins << " constant-velocity wins\n"
              << "  read " << read_s << " s, slam " << slam_s << " s (" << j["ms_per_scan"].get<double>()
              << " ms/scan, " << j["real_time_factor"].get<double>() << "x real time; CPU " << slam_cpu_s << " s, "
              << j["cpu_real_time_factor"].get<double>() << "x real time), map " << map_s << " s\n"
              << "  wrote " << out_dir << "/trajectory.tum" << (truth.empty() ? "" : ", truth.tum")
              << ", map.map, map.png, stats.json, summary.json\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "graph_slam: " << e.what() << "\n";
    return 1;
  }
}
