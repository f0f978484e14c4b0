#include "slam/slam_outputs.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "common/angles.hpp"
#include <ctime>
#include <iostream>
#include <stdexcept>

#include "slam/map_export.hpp"
#include "slam/map_file.hpp"
#include "slam/trajectory_metrics.hpp"
#include "common/atomic_file.hpp"
#include "common/tum.hpp"

namespace botlab {

namespace {

// Every file a run writes into its --out directory; summary.json, written last, marks the set complete.
const std::vector<std::string>& run_files() {
  static const std::vector<std::string> names = {"summary.json", "map.map",        "map.png",
                                                 "map.pgm",      "map.yaml",       "slam.log",
                                                 "trajectory.tum", "trajectory_optimized.tum", "truth.tum"};
  return names;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char s[32];
  std::strftime(s, sizeof s, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return s;
}

}  // namespace

void prepare_output_dir(const std::string& out_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir + ": cannot create the output directory: " + ec.message());
  // summary.json first: until this run writes its own, the directory claims no complete run.
  for (const std::string& name : run_files()) {
    const fs::path p = fs::path(out_dir) / name;
    if (fs::symlink_status(p, ec).type() == fs::file_type::regular && !fs::remove(p, ec) && ec)
      throw std::runtime_error(p.string() + ": cannot remove the previous run's file: " + ec.message());
  }
  // Temporaries of killed runs (common/atomic_file.hpp names them NAME.partial-PID-N).
  for (const auto& e : fs::directory_iterator(out_dir, ec)) {
    const std::string f = e.path().filename().string();
    for (const std::string& name : run_files())
      if (f.rfind(name + kPartialSuffix, 0) == 0) fs::remove(e.path(), ec);
  }
}

std::unique_ptr<LogWriter> open_slam_log(const std::string& out_dir) {
  prepare_output_dir(out_dir);
  return std::make_unique<LogWriter>((std::filesystem::path(out_dir) / "slam.log").string(), LogWriteMode::kAtomic);
}

SlamOutputs recording_outputs(const SlamRunOptions& opt, LogWriter* log, SlamMessageOutputs also) {
  SlamMessageOutputs o;
  const ChannelNames ch = opt.channels;
  o.pose = [log, ch, f = also.pose](const pose_xyt_t& m, int64_t t) {
    if (log) log->write(ch.slam_pose, t, m);
    if (f) f(m, t);
  };
  o.map = [log, ch, f = also.map](const occupancy_grid_t& m, int64_t t) {
    if (log) log->write(ch.slam_map, t, m);
    if (f) f(m, t);
  };
  o.particles = [log, ch, f = also.particles](const particles_t& m, int64_t t) {
    if (log) log->write(ch.slam_particles, t, m);
    if (f) f(m, t);
  };
  const bool quiet = opt.quiet;
  o.warning = also.warning ? also.warning : [quiet](const std::string& w) {
    if (!quiet) std::cerr << "\nslam_main: warning: " << w << "\n";
  };
  return message_outputs(std::move(o));
}

void configure_pose_echo(const SlamRunOptions& opt, SlamParams* params) {
  if (params->mode == SlamMode::kMappingOnly && opt.input_pose_channel() == opt.channels.slam_pose)
    params->publish_pose = false;
}

nlohmann::json slam_summary(const SlamSystem& system) {
  const SlamStats& s = system.stats();
  const SlamParams& p = system.params();
  const GridGeometry& g = system.map().geometry();
  nlohmann::json j;
  j["mode"] = slam_mode_name(p.mode);
  j["scans"] = s.scans_processed;
  j["scans_received"] = s.scans_received;
  j["scans_rejected"] = s.scans_rejected;
  j["scans_without_pose"] = s.scans_without_pose;
  j["scans_overflowed"] = s.scans_overflowed;
  j["poses_received"] = s.poses_received;
  j["poses_out_of_order"] = s.poses_out_of_order;
  j["odometry_received"] = s.odometry_received;
  j["odometry_jumps"] = s.odometry_jumps;
  j["odometry_rejected"] = s.odometry_rejected;
  j["odometry_out_of_order"] = s.odometry_out_of_order;
  j["odometry_disagreements"] = s.odometry_disagreements;
  j["odometry_frozen_scans"] = s.odometry_frozen_scans;
  j["scans_out_of_order"] = s.scans_out_of_order;
  j["scans_stamp_outliers"] = s.scans_stamp_outliers;
  j["odometry_stamp_outliers"] = s.odometry_stamp_outliers;
  j["poses_stamp_outliers"] = s.poses_stamp_outliers;
  j["stream_restarts"] = s.stream_restarts;
  j["scans_without_returns"] = s.scans_without_returns;
  j["scans_dropped_busy"] = s.scans_dropped_busy;
  j["maps_published"] = s.maps_published;
  j["hits_outside_map"] = s.hits_outside_map;
  j["beams_from_outside_map"] = s.beams_from_outside;
  j["scan_utime_span_s"] = static_cast<double>(s.last_scan_utime - s.first_scan_utime) * 1e-6;
  j["last_scan_period_s"] = s.last_scan_period_s;
  j["map"] = {{"origin_x", g.origin_x}, {"origin_y", g.origin_y}, {"width", g.width},
              {"height", g.height}, {"meters_per_cell", g.meters_per_cell}, {"grows", p.map_grows}};
  j["map_growths"] = s.map_growths;
  j["maps_deferred"] = s.maps_deferred;
  j["mapping"] = {{"hit_odds", p.mapping.hit_odds}, {"miss_odds", p.mapping.miss_odds},
                  {"max_range_m", p.mapping.max_range_m}, {"ray_stride", p.mapping.ray_stride},
                  {"clear_no_return", p.mapping.clear_no_return},
                  {"hit_depth_m", p.mapping.hit_depth_m}};
  if (p.mode != SlamMode::kMappingOnly) {
    const ParticleFilterParams& f = p.pf;
    j["particle_filter"] = {
        {"num_particles", f.num_particles}, {"seed", f.seed}, {"global_init", p.global_init},
        {"inject", f.inject}, {"log_likelihood_scale", f.log_likelihood_scale},
        {"resample_ess_fraction", f.resample_ess_fraction},
        {"action", {{"alpha1", f.action.alpha1}, {"alpha2", f.action.alpha2}, {"alpha3", f.action.alpha3},
                    {"alpha4", f.action.alpha4}}},
        {"sensor", {{"z_hit", f.sensor.z_hit}, {"z_rand", f.sensor.z_rand}, {"z_max", f.sensor.z_max},
                    {"sigma_hit_m", f.sensor.sigma_hit_m}, {"max_distance_m", f.sensor.max_distance_m},
                    {"beam_stride", f.sensor.beam_stride}}}};
    j["scans_mapped"] = s.scans_mapped;
    if (p.mode == SlamMode::kFullSlam) j["stationary"] = system.stationary();
    if (p.mode == SlamMode::kFullSlam)
      j["slam"] = {{"map_min_trans_m", p.slam_map_min_trans_m}, {"map_min_rot_rad", p.slam_map_min_rot_rad},
                   {"front_end", slam_front_end_name(p.front_end)}, {"scan_steps", p.slam_scan_steps},
                   {"scans_matched_for_steps", s.scan_steps},
                   {"ml_min_information_ratio", p.slam_ml_min_information_ratio},
                   {"ml_rejected", s.ml_rejected}, {"ml_degenerate_directions", s.ml_degenerate}};
    if (system.loop_closure_ran())
      j["loop_closure"] = {{"nodes", s.graph_nodes},
                           {"loop_attempts", s.loop_attempts}, {"loop_closures", s.loop_closures},
                           {"optimizations", s.optimizations}, {"local_matches_rejected", s.local_matches_rejected},
                           {"max_correction_m", s.max_correction_m}};
  }
  j["scan_import"] = {{"scan_period_s", p.scan_import.scan_period_s},
                      {"measure_scan_period", p.measure_scan_period},
                      {"start_offset_s", p.scan_import.start_offset_s},
                      {"min_range_m", p.scan_import.min_range_m}, {"max_range_m", p.scan_import.max_range_m}};
  return j;
}

void add_trajectory_results(const std::string& out_dir, const SlamSystem& system, const std::vector<TimedPose>& truth,
                            nlohmann::json* summary) {
  if (system.params().mode == SlamMode::kMappingOnly) return;
  const SlamStats& s = system.stats();
  const FilterQuality& q = system.filter_quality();
  (*summary)["filter"] = {
      {"updates", s.filter_updates},
      {"scans_lost", s.scans_lost},
      {"resamples", s.resamples},
      {"injected", s.injected},
      {"mean_best_log_likelihood_per_beam",
       s.filter_updates > 0 ? s.sum_log_likelihood_per_beam / static_cast<double>(s.filter_updates) : 0.0},
      {"min_effective_sample_size", s.min_effective_sample_size},
      {"last_best_log_likelihood_per_beam", q.best_log_likelihood_per_beam},
      {"last_lost", q.lost}};
  if (!out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    const std::filesystem::path d(out_dir);
    write_tum((d / "trajectory.tum").string(), system.trajectory());
    // Full SLAM with loop closure: the same scans at the final optimised graph (trajectory.tum is what
    // was published live).
    if (system.loop_closure_ran()) write_tum((d / "trajectory_optimized.tum").string(), system.optimized_trajectory());
    if (!truth.empty()) write_tum((d / "truth.tum").string(), truth);
  }
  if (truth.empty() || system.trajectory().empty()) {  // nothing to score: no figure, not a zero
    (*summary)["error"] = nullptr;
    return;
  }
  std::vector<TimedPose> sorted = truth;  // live input may arrive out of order
  std::stable_sort(sorted.begin(), sorted.end(), [](const TimedPose& a, const TimedPose& b) { return a.utime < b.utime; });
  const TrajectoryErrors e = trajectory_errors(system.trajectory(), sorted);
  const ErrorStats& st = e.stats;
  if (system.loop_closure_ran()) {
    const ErrorStats o = trajectory_errors(system.optimized_trajectory(), sorted).stats;
    (*summary)["error_optimized"] = {{"poses", o.count}, {"rmse_m", o.rmse_m}, {"max_m", o.max_m},
                                     {"rmse_heading_deg", rad2deg(o.rmse_heading_rad)}};
  }
  (*summary)["error"] = {{"poses", st.count},
                         {"unmatched", e.unmatched},
                         {"alignment", "start (first estimate put on the truth at its time)"},
                         {"mean_m", st.mean_m},
                         {"rmse_m", st.rmse_m},
                         {"max_m", st.max_m},
                         {"mean_heading_deg", rad2deg(st.mean_heading_rad)},
                         {"rmse_heading_deg", rad2deg(st.rmse_heading_rad)},
                         {"max_heading_deg", rad2deg(st.max_heading_rad)}};
}

void write_slam_outputs(const std::string& out_dir, const SlamSystem& system, const nlohmann::json& summary) {
  const std::filesystem::path d(out_dir);
  std::error_code ec;
  std::filesystem::create_directories(d, ec);
  if (ec) throw std::runtime_error(out_dir + ": cannot create the output directory: " + ec.message());
  save_map((d / "map.map").string(), system.map());
  save_map_png((d / "map.png").string(), system.map());
  save_map_pgm_yaml((d / "map.pgm").string(), system.map());
  // The run's stamp: when it finished and every file of the set with its size, so a reader can tell
  // this run's files from any other's.
  nlohmann::json s = summary;
  nlohmann::json files = nlohmann::json::object();
  for (const std::string& name : run_files()) {
    if (name == "summary.json") continue;
    const auto size = std::filesystem::file_size(d / name, ec);
    if (!ec) files[name] = size;
  }
  s["run"] = {{"finished_utc", utc_now()}, {"pid", static_cast<int64_t>(::getpid())}, {"files", files}};
  write_file_atomic((d / "summary.json").string(), s.dump(2) + "\n");
}

}  // namespace botlab
