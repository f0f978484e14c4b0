// slam_main: botlab's SLAM process. Modes:
//   --mapping-only                  map from the poses on SLAM_POSE (or --pose-channel TRUE_POSE) and LIDAR
//   --localization-only FILE.map    Monte Carlo localization in a fixed map (ODOMETRY + LIDAR)
//   (no mode flag)                  full SLAM from (0, 0, 0) (ODOMETRY + LIDAR): the particle filter, or with
//                                   slam.front_end: scan_match graph SLAM's scan matching and pose graph
// Live on the LCM URL by default (lcm-logplayer can drive it), or offline with --log IN.log --out DIR.
#include <cmath>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "common/channels.hpp"
#include "common/config_file.hpp"
#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "common/lcm_url.hpp"
#include "slam/lcm_slam_node.hpp"
#include "slam/map_file.hpp"
#include "slam/slam_offline.hpp"

using namespace botlab;

namespace {

// --scan-start-offset auto on a log: which end of the revolution LIDAR's utime marks, from when the
// scans and the odometry reached the recorder (common/lcm_convert.hpp, detect_scan_stamp).
ScanStampCheck scan_stamp_of_log(const std::string& path, const ChannelNames& ch, double period_s) {
  std::vector<int64_t> scans, odom;
  LogReader reader(path);
  reader.set_warning_sink([](const std::string&) {});  // the real run reports them
  reader.on<lidar_t>(ch.lidar, [&](const lidar_t& m, int64_t event) { scans.push_back(event - m.utime); });
  reader.on<odometry_t>(ch.odometry, [&](const odometry_t& m, int64_t event) { odom.push_back(event - m.utime); });
  reader.run([] { return OfflineStopSignals::caught() == 0; });
  return detect_scan_stamp(scans, odom, period_s);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"slam_main: occupancy-grid mapping, localization and SLAM on LCM or on a log file"};
  SlamParams params;
  SlamRunOptions opt;
  bool mapping_only = false;
  std::string localization_map, log_path, lcm_url;
  double map_w = 10.0, map_h = 10.0, res = 0.05;
  std::vector<double> origin;
  double scan_period = -1.0;
  ParticleFilterParams& pf = params.pf;
  std::vector<double> initial;
  bool no_progress = false;

  app.add_flag("--mapping-only", mapping_only, "map with given poses (SLAM_POSE, or --pose-channel), no localization");
  app.add_option("--localization-only", localization_map, "Monte Carlo localization in this fixed .map")
      ->check(CLI::ExistingFile);
  app.add_option("--log", log_path, "offline: read this LCM log as fast as possible instead of subscribing")
      ->check(CLI::ExistingFile);
  app.add_option("--out", opt.out_dir,
                 "write map.map, map.png, map.pgm + map.yaml, slam.log and summary.json here (offline: required)");
  app.add_option("--max-scans", opt.max_scans, "offline: only the log's first this many scans (0: all)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--pose-channel", opt.pose_channel,
                 "mapping-only: the pose input (default: the SLAM pose channel; TRUE_POSE = ground truth)");
  // Without --map-width/--map-height/--map-origin the map grows as the robot goes (SlamParams::map_grows).
  app.add_option("--map-width", map_w,
                 "a fixed map, clipped at its edge, this wide in metres (default: the map grows as needed)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--map-height", map_h, "a fixed map this high, metres (default: grows)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--map-resolution", res, "metres per cell")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--map-origin", origin,
                 "a fixed map with this lower-left corner (default size 10 m x 10 m; without any of these flags the "
                 "map grows, and a fixed one is centred on 0, 0)")
      ->expected(2);
  app.add_option("--scan-period", scan_period,
                 "seconds one revolution takes, to spread the times of scans stamped at once (-1: measured "
                 "between scans, else 0.2; 0: instantaneous scans)")->capture_default_str();
  std::string start_offset = "auto";
  app.add_option("--scan-start-offset", start_offset,
                 "where the revolution starts relative to the scan's utime, in periods (scans stamped at once): "
                 "0 = utime is the start, -1 = the end; auto = offline, from when the scans reached the log "
                 "relative to the odometry (real botlab logs: the end), else 0")->capture_default_str();
  const std::string mcl = "Localization and SLAM (particle filter)";
  auto* particles_opt = app.add_option("--num-particles", pf.num_particles,
                                       "a fixed particle count (default: localization starts with 1000 and adapts "
                                       "the count by KLD sampling, filter.kld.*; full SLAM 300)")
                            ->check(CLI::PositiveNumber)->group(mcl);
  app.add_option("--seed", pf.seed, "random seed (same seed + input = same output)")->capture_default_str()->group(mcl);
  app.add_flag("--global", params.global_init, "localization: start with particles over the whole free space")
      ->group(mcl);
  app.add_flag("--inject,!--no-inject", pf.inject,
               "localization: augmented MCL, inject random particles when the fit drops (kidnapped robot)")
      ->group(mcl);
  app.add_option("--initial-pose", initial, "x y theta: the start pose (default 0 0 0)")->expected(3)->group(mcl);
  ParamSchema schema = slam_param_schema(&params);  // the knobs: --config FILE (YAML), --set KEY=VALUE
  ConfigFlags config;
  config.add_to(app);
  app.add_flag("--no-progress", no_progress, "no progress bar");
  app.add_flag("--quiet,-q", opt.quiet, "no warnings or final line on stderr");
  SlamLiveOptions live;
  app.add_option("--busy-ms-per-scan", live.busy_ms_per_scan,
                 "live, tests: spend this many ms on the CPU after each scan, as a slower machine would "
                 "(scans that queue meanwhile are dropped but the newest)")
      ->capture_default_str()->check(CLI::Range(0.0, 10000.0));
  add_channel_flags(app, opt.channels);
  add_lcm_url_flag(app, lcm_url);
  CLI11_PARSE(app, argc, argv);
  if (const auto status = config.exit_status(schema, "slam_main")) return *status;
  opt.progress = !no_progress;

  if (mapping_only && !localization_map.empty()) {
    std::cerr << "slam_main: --mapping-only and --localization-only exclude each other\n";
    return 2;
  }
  params.mode = mapping_only ? SlamMode::kMappingOnly
                             : (localization_map.empty() ? SlamMode::kFullSlam : SlamMode::kLocalizationOnly);
  // Full SLAM: 300 particles are as accurate as 1000 on the shipped logs (scripts/slam_benchmark.sh) at a
  // third of the time.
  constexpr int kFullSlamDefaultParticles = 300;
  if (params.mode == SlamMode::kFullSlam && particles_opt->count() == 0) pf.num_particles = kFullSlamDefaultParticles;
  // A count given stays fixed (full SLAM's always does, SlamSystem).
  if (particles_opt->count() > 0) pf.kld.enabled = false;
  if (!initial.empty()) params.initial_pose = {initial[0], initial[1], initial[2]};
  if (pf.inject && params.mode != SlamMode::kLocalizationOnly) {
    // Random particles on a map being built would map the scan from wherever they win.
    std::cerr << "slam_main: --inject needs --localization-only FILE.map\n";
    return 2;
  }
  if (params.global_init && params.mode != SlamMode::kLocalizationOnly) {
    std::cerr << "slam_main: --global needs --localization-only FILE.map\n";
    return 2;
  }
  if (params.mode == SlamMode::kLocalizationOnly) {
    try {
      params.localization_map = load_map(localization_map);
    } catch (const std::exception& e) {
      std::cerr << "slam_main: " << e.what() << "\n";
      return 2;
    }
  }

  GridGeometry& g = params.map_geometry;
  params.map_grows = app.count("--map-width") + app.count("--map-height") + app.count("--map-origin") == 0;
  if (params.map_grows && params.map_block_m < res) {
    std::cerr << "slam_main: --map-block " << params.map_block_m << " is smaller than a cell (" << res << " m)\n";
    return 2;
  }
  g.meters_per_cell = res;
  g.width = static_cast<int>(std::lround(map_w / res));
  g.height = static_cast<int>(std::lround(map_h / res));
  if (g.width <= 0 || g.height <= 0 || g.width > 20000 || g.height > 20000) {
    std::cerr << "slam_main: map of " << g.width << " x " << g.height << " cells is out of range\n";
    return 2;
  }
  g.origin_x = origin.empty() ? -0.5 * g.width * res : origin[0];
  g.origin_y = origin.empty() ? -0.5 * g.height * res : origin[1];
  if (start_offset != "auto") {
    try {
      std::size_t used = 0;
      params.scan_import.start_offset_s = std::stod(start_offset, &used);
      if (used != start_offset.size() || !std::isfinite(params.scan_import.start_offset_s)) throw std::invalid_argument("");
    } catch (const std::exception&) {
      std::cerr << "slam_main: --scan-start-offset " << start_offset << ": not a number of periods or 'auto'\n";
      return 2;
    }
  }
  // Offline, SIGINT / SIGTERM from here on stop the run, which then writes what it has.
  std::unique_ptr<OfflineStopSignals> stop_signals;
  if (!log_path.empty()) stop_signals = std::make_unique<OfflineStopSignals>();
  if (start_offset == "auto" && !log_path.empty()) {
    try {
      const ScanStampCheck c = scan_stamp_of_log(log_path, opt.channels,
                                                 scan_period > 0.0 ? scan_period : params.scan_import.scan_period_s);
      if (c.decided) params.scan_import.start_offset_s = c.start_offset_s;
      if (c.decided && !opt.quiet)
        std::cerr << "slam_main: " << opt.channels.lidar << " utime marks the "
                  << (c.start_offset_s < 0 ? "end" : "start") << " of each revolution (scans reach the log "
                  << 1e3 * (c.scan_min_latency_s - c.odometry_min_latency_s) << " ms after "
                  << opt.channels.odometry << " at the least)\n";
    } catch (const std::exception& e) {
      std::cerr << "slam_main: " << e.what() << "\n";
      return 1;
    }
  }
  if (scan_period >= 0.0) {
    params.measure_scan_period = false;
    params.scan_import.scan_period_s = scan_period;
  }

  try {
    if (!log_path.empty()) {
      if (opt.out_dir.empty()) {
        std::cerr << "slam_main: --log needs --out DIR\n";
        return 2;
      }
      const OfflineResult r = run_slam_offline(log_path, opt, params);
      return r.stats.scans_processed > 0 ? 0 : 1;  // nothing mapped: a wrong channel or not a log
    }
    return run_slam_live(resolve_lcm_url(lcm_url), opt, params, live);
  } catch (const std::exception& e) {
    std::cerr << "slam_main: " << e.what() << "\n";
    return 1;
  }
}
