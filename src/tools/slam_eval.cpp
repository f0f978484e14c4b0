// slam_eval: scores a slam_main output directory against a log's ground truth (DESIGN.md section 6).
//   slam_eval DIR --log IN.log [--truth-map TRUTH.map] [--json] [--truth-time-offset S]
// Reads DIR/trajectory.tum (one pose per scan at the scan's end time) and DIR/map.map; from the log,
// TRUE_POSE (truth) and ODOMETRY (the baseline). Reports the absolute trajectory error (mean, RMSE,
// max position error; mean and max heading error) of the estimate and of raw odometry, both after
// aligning the start (the one rigid transform that puts the first pose on the truth at its time), and
// with --truth-map the map correlation and coverage (slam/map_metrics.hpp).
// Writes DIR/eval/{truth,trajectory,odometry}.tum: the truth interpolated at the estimate's times and
// the two aligned trajectories at the same times, so `evo_ape tum truth.tum trajectory.tum` (no -a,
// exact timestamp association) prints the same RMSE, mean and max.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/angles.hpp"
#include "common/channels.hpp"
#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "common/tum.hpp"
#include "slam/map_file.hpp"
#include "slam/map_metrics.hpp"
#include "slam/trajectory_metrics.hpp"

using namespace botlab;
namespace fs = std::filesystem;

namespace {

nlohmann::json stats_json(const TrajectoryErrors& e) {
  const ErrorStats& s = e.stats;
  return {{"poses", s.count},          {"unmatched", e.unmatched},
          {"mean_m", s.mean_m},        {"rmse_m", s.rmse_m},
          {"max_m", s.max_m},          {"mean_heading_deg", rad2deg(s.mean_heading_rad)},
          {"rmse_heading_deg", rad2deg(s.rmse_heading_rad)}, {"max_heading_deg", rad2deg(s.max_heading_rad)}};
}

// Odometry at the estimate's times (interpolated), for the baseline on exactly the same poses.
std::vector<TimedPose> resample(const std::vector<TimedPose>& src, const std::vector<TimedPose>& at) {
  std::vector<TimedPose> out;
  for (const TimedPose& p : at) {
    Pose2D q;
    if (truth_at(src, p.utime, TrajectoryErrorParams{}.max_truth_gap_us, &q)) out.push_back({p.utime, q});
  }
  return out;
}

void write_eval_tum(const std::string& dir, const TrajectoryErrors& est, const TrajectoryErrors& odo) {
  fs::create_directories(dir);
  std::vector<TimedPose> truth, traj, odom;
  for (const PoseError& e : est.per_pose) {
    truth.push_back({e.utime, e.truth});
    traj.push_back({e.utime, e.estimate});
  }
  for (const PoseError& e : odo.per_pose) odom.push_back({e.utime, e.estimate});
  write_tum(dir + "/truth.tum", truth);
  write_tum(dir + "/trajectory.tum", traj);
  write_tum(dir + "/odometry.tum", odom);
}

void print_row(const char* name, const nlohmann::json& j) {
  std::printf("%-22s %6lld poses  mean %7.2f cm  RMSE %7.2f cm  max %7.2f cm  heading mean %6.2f deg  max %6.2f deg\n",
              name, static_cast<long long>(j["poses"].get<int64_t>()), 100 * j["mean_m"].get<double>(),
              100 * j["rmse_m"].get<double>(), 100 * j["max_m"].get<double>(), j["mean_heading_deg"].get<double>(),
              j["max_heading_deg"].get<double>());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"slam_eval: trajectory error (vs TRUE_POSE, start aligned) and map quality of a slam_main output"};
  std::string dir, log_path, truth_map;
  bool json = false, no_align = false;
  double offset_s = 0.0;
  ChannelNames ch;
  app.add_option("DIR", dir, "slam_main --out directory (trajectory.tum, map.map)")->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--log", log_path, "the input log: TRUE_POSE (truth) and ODOMETRY (baseline)")->required()
      ->check(CLI::ExistingFile);
  app.add_option("--truth-map", truth_map, "ground-truth .map: map correlation and coverage")
      ->check(CLI::ExistingFile);
  app.add_option("--truth-time-offset", offset_s,
                 "ALSO report the errors with truth read this many seconds later than the estimate's time "
                 "(truth stamped late); the plain figures are always reported")->capture_default_str();
  app.add_flag("--json", json, "print JSON instead of text");
  app.add_flag("--no-align", no_align,
               "score in the log's frame without aligning the start (localization on a map in the truth's "
               "frame, e.g. after --global)");
  add_channel_flags(app, ch);
  CLI11_PARSE(app, argc, argv);

  try {
    const std::string traj_path = dir + "/trajectory.tum";
    if (!fs::exists(traj_path))
      throw std::runtime_error(traj_path + ": missing (made by slam_main in localization or full SLAM mode)");
    const std::vector<TimedPose> est = read_tum(traj_path);
    std::vector<TimedPose> truth, odom;
    LogReader reader(log_path);
    reader.set_warning_sink([](const std::string& w) { std::cerr << "slam_eval: " << w << "\n"; });
    reader.on<pose_xyt_t>(ch.true_pose, [&](const pose_xyt_t& m, int64_t) { truth.push_back(timed_pose_from_msg(m)); });
    reader.on<odometry_t>(ch.odometry, [&](const odometry_t& m, int64_t) { odom.push_back(timed_pose_from_msg(m)); });
    reader.run();
    auto by_time = [](const TimedPose& a, const TimedPose& b) { return a.utime < b.utime; };
    std::stable_sort(truth.begin(), truth.end(), by_time);
    std::stable_sort(odom.begin(), odom.end(), by_time);
    if (truth.empty()) throw std::runtime_error(log_path + ": no " + ch.true_pose + " message (no ground truth)");

    nlohmann::json out;
    out["dir"] = dir;
    out["log"] = log_path;
    out["alignment"] = "start: the estimate (and odometry) moved rigidly so the first pose matches the truth at its time";
    TrajectoryErrorParams p;
    p.align_start = !no_align;
    if (no_align) out["alignment"] = "none: the estimate and odometry as logged, in the truth's frame";
    const TrajectoryErrors e = trajectory_errors(est, truth, p);
    const TrajectoryErrors o = trajectory_errors(resample(odom, est), truth, p);
    out["trajectory"] = stats_json(e);
    out["odometry"] = odom.empty() ? nlohmann::json(nullptr) : stats_json(o);
    if (offset_s != 0.0) {
      TrajectoryErrorParams q = p;
      q.truth_time_offset_us = static_cast<int64_t>(offset_s * 1e6);
      out["truth_time_offset_s"] = offset_s;
      out["trajectory_with_offset"] = stats_json(trajectory_errors(est, truth, q));
      if (!odom.empty()) out["odometry_with_offset"] = stats_json(trajectory_errors(resample(odom, est), truth, q));
    }
    write_eval_tum(dir + "/eval", e, o);
    if (!truth_map.empty()) {
      const std::string map_path = dir + "/map.map";
      const MapComparison c = compare_maps(load_map(map_path), load_map(truth_map));
      out["map"] = {{"truth_map", truth_map},     {"correlation", c.correlation},
                    {"coverage", c.coverage},     {"known_in_both", c.known_in_both},
                    {"disagreement_share", c.disagreement_share}};
    }
    if (json) {
      std::cout << out.dump(2) << "\n";
      return 0;
    }
    std::printf("slam_eval %s vs %s (%s), %s\n", dir.c_str(), log_path.c_str(), ch.true_pose.c_str(),
                no_align ? "not aligned" : "start aligned");
    print_row("trajectory", out["trajectory"]);
    if (!odom.empty()) print_row("odometry (baseline)", out["odometry"]);
    if (offset_s != 0.0) {
      char name[64];
      std::snprintf(name, sizeof name, "trajectory (+%.3f s)", offset_s);
      print_row(name, out["trajectory_with_offset"]);
      if (!odom.empty()) {
        std::snprintf(name, sizeof name, "odometry (+%.3f s)", offset_s);
        print_row(name, out["odometry_with_offset"]);
      }
    }
    if (out.contains("map"))
      std::printf("map                    correlation %.4f  coverage %.4f  (vs %s)\n",
                  out["map"]["correlation"].get<double>(), out["map"]["coverage"].get<double>(), truth_map.c_str());
    std::printf("evo: evo_ape tum %s/eval/truth.tum %s/eval/trajectory.tum gives the same numbers\n", dir.c_str(),
                dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "slam_eval: " << e.what() << "\n";
    return 1;
  }
}
