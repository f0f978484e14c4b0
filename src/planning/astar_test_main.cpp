// astar_test: runs A* test cases (botlab's format: NAME.map + NAME_poses.txt) and says, for every
// start/goal pair, whether it correctly found a path or correctly found none; checks every path for
// safety against the robot radius (every waypoint and every point between waypoints); prints
// PASSED/FAILED per map and timing statistics; exits 1 when anything failed.
//
//   astar_test                          every case in the project's data/astar/
//   astar_test --dir DIR                every case in DIR (e.g. ../shared/botlab/astar)
//   astar_test --map FILE --poses FILE  one case
//   --json FILE                         a per-pair report
//   --config FILE, --set KEY=VALUE      A*'s settings (astar.robot_radius_m, astar.obstacle_cost_weight, ...;
//                                       --print-config lists them); the radius defaults to the Mbot's, as in
//                                       motion_planner (planning/robot_radius.hpp)
//   --check-optimal                     compare each path with a brute-force Dijkstra reference: a pair is
//                                       then judged by the reference (path or none, same length when the
//                                       obstacle cost is off), as the file's expectations hold for one radius only
//   --strict                            a malformed poses line fails its map (default: reported, skipped)
//   --skip-missing                      exit 77 (CTest's "skipped") when --dir does not exist
//   --repeat N, --cpu-time              timing: N runs per pair; thread CPU time instead of wall time
//
// A malformed poses line (botlab's convex_poses.txt has one of four numbers) is reported as
// "file:line: ..." and that pair is skipped; the other pairs are still run and judged.
// Planning time per query = A* + waypoint pruning (the distance grid is built once per map, timed apart).
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/config_file.hpp"
#include "planning/astar.hpp"
#include "planning/astar_cases.hpp"
#include "planning/dijkstra_reference.hpp"
#include "planning/path_pruning.hpp"
#include "planning/path_safety.hpp"
#include "planning/summary_stats.hpp"
#include "slam/map_file.hpp"

#ifndef BOTLAB_DATA_DIR
#define BOTLAB_DATA_DIR "data"
#endif

namespace {

using namespace botlab;
using Clock = std::chrono::steady_clock;

constexpr int kSkipExitCode = 77;
constexpr double kOptimalTolerance = 1e-6;

struct Options {
  std::string dir;
  std::string map;
  std::string poses;
  std::string json;
  AStarParams astar;
  int repeat = 1;
  bool check_optimal = false;
  bool strict = false;
  bool skip_missing = false;
  bool quiet = false;
  bool cpu_clock = false;  // time queries by this thread's CPU time (immune to preemption on a busy machine)
};

struct PairReport {
  AStarQuery query;
  bool found = false;
  bool safe = true;
  bool correct = false;
  bool passed = false;
  std::string status;
  std::string message;
  std::string safety_problem;
  double min_clearance_m = 0.0;
  double grid_length_m = 0.0;
  double length_m = 0.0;
  std::size_t waypoints = 0;
  std::vector<Pose2D> path;  // the pruned path (empty when none)
  std::size_t expansions = 0;
  double time_us = 0.0;
  double reference_length_m = -1.0;  // --check-optimal: Dijkstra's length, < 0 when no path
  bool optimal_ok = true;
};

struct MapReport {
  AStarCaseFiles files;
  std::string error;
  std::vector<std::string> problems;
  std::vector<PairReport> pairs;
  double map_setup_ms = 0.0;  // distance grid + cost table + regions, once per map
  bool passed = false;
};

// The cell of a world point, or (-1, -1) when it lies outside the map (checked before converting to int).
CellIndex cell_or_outside(const GridGeometry& geo, double x, double y) {
  const double gx = geo.world_to_grid_x(x), gy = geo.world_to_grid_y(y);
  if (!(gx >= 0.0 && gy >= 0.0 && gx < geo.width && gy < geo.height)) return {-1, -1};
  return geo.world_to_cell(x, y);
}

double micros_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

double thread_cpu_micros() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

PairReport run_pair(AStarPlanner& planner, const OccupancyGrid& grid, const std::vector<uint8_t>* reference_mask,
                    const AStarQuery& q, const Options& opt, std::vector<double>* all_times) {
  PairReport r;
  r.query = q;
  PruneParams prune;
  prune.clearance_m = opt.astar.robot_radius_m;
  const Pose2D start{q.start_x, q.start_y, 0.0}, goal{q.goal_x, q.goal_y, 0.0};
  PlanResult result;
  std::vector<Pose2D> path;
  std::vector<double> times;
  for (int k = 0; k < opt.repeat; ++k) {
    const Clock::time_point t0 = Clock::now();
    const double c0 = opt.cpu_clock ? thread_cpu_micros() : 0.0;
    planner.plan(start.x, start.y, goal.x, goal.y, &result);
    path = make_path(result, planner.distances(), start, goal, std::nullopt, prune);
    times.push_back(opt.cpu_clock ? thread_cpu_micros() - c0 : micros_since(t0));
  }
  all_times->insert(all_times->end(), times.begin(), times.end());
  r.time_us = summarize(times).median;
  r.found = result.found();
  r.status = to_string(result.status);
  r.message = result.message;
  r.expansions = result.expansions;
  r.correct = r.found == q.should_exist;
  if (r.found) {
    const PathSafety s = check_path_safety(path, planner.distances(), opt.astar.robot_radius_m);
    r.safe = s.safe;
    r.safety_problem = s.problem;
    r.min_clearance_m = s.min_clearance_m;
    r.grid_length_m = result.grid_length_m;
    r.length_m = path_length(path);
    r.waypoints = path.size();
    r.path = path;
  }
  if (reference_mask) {
    const GridGeometry& geo = grid.geometry();
    r.reference_length_m = dijkstra_shortest_length(*reference_mask, geo, cell_or_outside(geo, q.start_x, q.start_y),
                                                    cell_or_outside(geo, q.goal_x, q.goal_y));
    const bool ref_found = r.reference_length_m >= 0.0;
    // The file's expectations hold for its robot (0.1 m); with other parameters the reference decides.
    r.correct = r.found == ref_found;
    if (ref_found != r.found) {
      r.optimal_ok = false;
    } else if (r.found) {
      const double diff = r.grid_length_m - r.reference_length_m;
      // With the obstacle cost off A* must be exactly shortest; with it on, never shorter than shortest.
      r.optimal_ok = opt.astar.obstacle_cost_weight == 0.0 ? std::fabs(diff) <= kOptimalTolerance
                                                           : diff >= -kOptimalTolerance;
    }
  }
  r.passed = r.correct && r.safe && r.optimal_ok;
  return r;
}

void print_pair(const PairReport& r, std::size_t index, const Options& opt) {
  const AStarQuery& q = r.query;
  const bool expect = opt.check_optimal ? r.reference_length_m >= 0.0 : q.should_exist;
  std::printf("  pair %zu (line %d): (%.3f, %.3f) -> (%.3f, %.3f), expected %s%s: ", index + 1, q.line, q.start_x,
              q.start_y, q.goal_x, q.goal_y, expect ? "a path" : "no path",
              opt.check_optimal ? (q.should_exist == expect ? " (Dijkstra, as the file)" : " (Dijkstra; the file says otherwise)")
                                : "");
  if (r.found) {
    std::printf("found, %s, %.3f m (A* %.3f m), %zu waypoints, %.1f us", r.safe ? "safe" : "UNSAFE", r.length_m,
                r.grid_length_m, r.waypoints, r.time_us);
  } else {
    std::printf("none [%s: %s], %.1f us", r.status.c_str(), r.message.c_str(), r.time_us);
  }
  if (opt.check_optimal) {
    if (r.reference_length_m >= 0.0)
      std::printf(", Dijkstra %.6f m%s", r.reference_length_m, r.optimal_ok ? "" : " MISMATCH");
    else
      std::printf(", Dijkstra: none%s", r.optimal_ok ? "" : " MISMATCH");
  }
  std::printf("  %s\n", r.passed ? "ok" : "WRONG");
  if (!r.safe) std::printf("    unsafe: %s\n", r.safety_problem.c_str());
}

MapReport run_case(const AStarCaseFiles& files, const Options& opt, std::vector<double>* all_times) {
  MapReport m;
  m.files = files;
  OccupancyGrid grid;
  PosesFile poses;
  try {
    grid = load_map(files.map_path);
    poses = read_poses_file(files.poses_path);
  } catch (const std::exception& e) {
    m.error = e.what();
    return m;
  }
  m.problems = poses.problems;
  AStarPlanner planner(opt.astar);
  const Clock::time_point t0 = Clock::now();
  planner.set_map(grid);
  m.map_setup_ms = micros_since(t0) * 1e-3;
  std::vector<uint8_t> mask;
  if (opt.check_optimal)
    mask = brute_force_traversable(grid, opt.astar.robot_radius_m, opt.astar.unknown_is_blocked,
                                   opt.astar.occupied_threshold);
  for (const AStarQuery& q : poses.queries)
    m.pairs.push_back(run_pair(planner, grid, opt.check_optimal ? &mask : nullptr, q, opt, all_times));
  m.passed = !poses.queries.empty() && (!opt.strict || m.problems.empty());
  for (const PairReport& p : m.pairs) m.passed = m.passed && p.passed;
  return m;
}

nlohmann::json to_json(const MapReport& m) {
  nlohmann::json j;
  j["name"] = m.files.name;
  j["map"] = m.files.map_path;
  j["poses"] = m.files.poses_path;
  j["passed"] = m.passed;
  j["error"] = m.error;
  j["problems"] = m.problems;
  j["map_setup_ms"] = m.map_setup_ms;
  j["pairs"] = nlohmann::json::array();
  for (const PairReport& p : m.pairs) {
    nlohmann::json q;
    q["line"] = p.query.line;
    q["start"] = {p.query.start_x, p.query.start_y};
    q["goal"] = {p.query.goal_x, p.query.goal_y};
    q["expected"] = p.query.should_exist;  // as the file says (with --check-optimal the reference decides)
    q["found"] = p.found;
    q["correct"] = p.correct;
    q["safe"] = p.safe;
    q["passed"] = p.passed;
    q["status"] = p.status;
    q["reason"] = p.message;
    q["grid_length_m"] = p.grid_length_m;
    q["length_m"] = p.length_m;
    q["waypoints"] = p.waypoints;
    q["path"] = nlohmann::json::array();
    for (const Pose2D& w : p.path) q["path"].push_back({w.x, w.y, w.theta});
    q["expansions"] = p.expansions;
    q["planning_time_us"] = p.time_us;
    if (p.found) q["min_clearance_m"] = p.min_clearance_m;
    if (!p.safety_problem.empty()) q["safety_problem"] = p.safety_problem;
    if (p.reference_length_m >= 0.0 || !p.optimal_ok) {
      q["dijkstra_length_m"] = p.reference_length_m;
      q["optimal_ok"] = p.optimal_ok;
    }
    j["pairs"].push_back(q);
  }
  return j;
}

nlohmann::json stats_json(const SummaryStats& s) {
  return {{"count", s.count}, {"min", s.min}, {"mean", s.mean}, {"median", s.median}, {"max", s.max}, {"std", s.stddev}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A* test cases: correct path / no path, path safety, timing"};
  Options opt;
  ParamSchema schema;
  schema.add_all("astar", astar_param_schema(&opt.astar));  // the keys of motion_planner's astar.*
  ConfigFlags config;
  config.add_to(app);
  app.add_option("--dir", opt.dir, "run every NAME.map + NAME_poses.txt in this directory (default: data/astar)");
  app.add_option("--map", opt.map, "one case: the map (with --poses)");
  app.add_option("--poses", opt.poses, "one case: the poses file (with --map)");
  app.add_option("--json", opt.json, "write a per-pair JSON report here");
  app.add_option("--repeat", opt.repeat, "plan each pair this many times (timing)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--check-optimal", opt.check_optimal, "compare every path length with a Dijkstra reference");
  app.add_flag("--strict", opt.strict, "a malformed poses line fails its map");
  app.add_flag("--skip-missing", opt.skip_missing, "exit 77 (skipped) when --dir does not exist");
  app.add_flag("--cpu-time", opt.cpu_clock, "time queries by thread CPU time instead of wall time (busy machines)");
  app.add_flag("-q,--quiet", opt.quiet, "print only the per-map verdicts and the summary");
  CLI11_PARSE(app, argc, argv);
  if (const auto status = config.exit_status(schema, "astar_test")) return *status;

  std::vector<AStarCaseFiles> cases;
  if (!opt.map.empty() || !opt.poses.empty()) {
    if (opt.map.empty() || opt.poses.empty() || !opt.dir.empty()) {
      std::cerr << "astar_test: --map and --poses go together (and without --dir)\n";
      return 2;
    }
    cases.push_back({std::filesystem::path(opt.map).stem().string(), opt.map, opt.poses});
  } else {
    if (opt.dir.empty()) opt.dir = std::string(BOTLAB_DATA_DIR) + "/astar";
    if (opt.skip_missing && !std::filesystem::is_directory(opt.dir)) {
      std::printf("astar_test: %s does not exist: SKIPPED\n", opt.dir.c_str());
      return kSkipExitCode;
    }
    try {
      cases = find_cases(opt.dir);
    } catch (const std::exception& e) {
      std::cerr << "astar_test: " << e.what() << "\n";
      return 2;
    }
    if (cases.empty()) {
      std::cerr << "astar_test: no NAME.map + NAME_poses.txt in " << opt.dir << "\n";
      return 2;
    }
  }

  std::printf("astar_test: robot radius %.3f m, obstacle cost weight %.3f within %.3f m (exponent %.2f), unknown %s\n",
              opt.astar.robot_radius_m, opt.astar.obstacle_cost_weight, opt.astar.obstacle_cost_distance_m,
              opt.astar.obstacle_cost_exponent, opt.astar.unknown_is_blocked ? "blocked" : "free");
  std::vector<double> times;
  std::vector<MapReport> reports;
  bool all_passed = true;
  std::size_t pairs = 0, skipped_lines = 0;
  for (const AStarCaseFiles& c : cases) {
    MapReport m = run_case(c, opt, &times);
    if (!opt.quiet) {
      std::printf("== %s (%s, %s)\n", c.name.c_str(), c.map_path.c_str(), c.poses_path.c_str());
      for (std::size_t i = 0; i < m.pairs.size(); ++i) print_pair(m.pairs[i], i, opt);
    }
    for (const std::string& p : m.problems) std::printf("  WARNING %s\n", p.c_str());
    if (!m.error.empty()) std::printf("  ERROR %s\n", m.error.c_str());
    std::size_t ok = 0;
    for (const PairReport& p : m.pairs) ok += p.passed ? 1 : 0;
    std::printf("%s: %s (%zu/%zu pairs correct%s, map setup %.2f ms)\n", c.name.c_str(),
                m.passed ? "PASSED" : "FAILED", ok, m.pairs.size(),
                m.problems.empty() ? "" : (", " + std::to_string(m.problems.size()) + " poses-file problem(s)").c_str(),
                m.map_setup_ms);
    all_passed = all_passed && m.passed;
    pairs += m.pairs.size();
    skipped_lines += m.problems.size();
    reports.push_back(std::move(m));
  }
  const SummaryStats st = summarize(times);
  std::printf("planning time per query (us, %s, A* + pruning, %zu samples): min %.1f mean %.1f median %.1f max %.1f std %.1f\n",
              opt.cpu_clock ? "thread CPU time" : "wall time", st.count, st.min, st.mean, st.median, st.max, st.stddev);
  std::printf("%s: %zu maps, %zu pairs%s\n", all_passed ? "ALL PASSED" : "FAILED", reports.size(), pairs,
              skipped_lines ? (", " + std::to_string(skipped_lines) + " poses-file problem(s) reported").c_str() : "");

  if (!opt.json.empty()) {
    nlohmann::json j;
    j["params"] = {{"robot_radius_m", opt.astar.robot_radius_m},
                   {"obstacle_cost_weight", opt.astar.obstacle_cost_weight},
                   {"obstacle_cost_distance_m", opt.astar.obstacle_cost_distance_m},
                   {"obstacle_cost_exponent", opt.astar.obstacle_cost_exponent},
                   {"unknown_is_blocked", opt.astar.unknown_is_blocked},
                   {"repeat", opt.repeat},
                   {"clock", opt.cpu_clock ? "thread_cpu" : "wall"}};
    j["maps"] = nlohmann::json::array();
    for (const MapReport& m : reports) j["maps"].push_back(to_json(m));
    j["timing_us"] = stats_json(st);
    j["passed"] = all_passed;
    std::ofstream out(opt.json);
    out << j.dump(2) << "\n";
    if (!out) {
      std::cerr << "astar_test: cannot write " << opt.json << "\n";
      return 2;
    }
  }
  return all_passed ? 0 : 1;
}
