// slam_eval: scores a slam_main output directory against a log's ground truth (docs/design.md section 7).
//   slam_eval DIR --log IN.log [--truth-map TRUTH.map] [--json] [--truth-time-offset S|auto]
//             [--truth-restamp] [--truth-follow-drift] [--best-fit]
// Reads DIR/trajectory.tum (one pose per scan at the scan's end time) and DIR/map.map; from the log,
// TRUE_POSE (truth) and ODOMETRY (the baseline). Reports the absolute trajectory error (mean, RMSE,
// max position error; mean and max heading error) of the estimate and of raw odometry, both after
// aligning the start (the one rigid transform that puts the first pose on the truth at its time), and
// with --truth-map the map correlation and coverage (slam/map_metrics.hpp).
// Writes DIR/eval/{truth,trajectory,odometry}.tum: the truth interpolated at the estimate's times and
// the two aligned trajectories at the same times, so `evo_ape tum truth.tum trajectory.tum` (no -a,
// exact timestamp association) prints the same RMSE, mean and max.
// The plain figures (truth as logged, start aligned) always come first. Diagnostics of the truth, each
// reported as its own labelled row next to them (slam/trajectory_metrics.hpp), never instead:
//  --truth-time-offset S|auto  truth read S seconds later; auto: the lag measured from the motion
//                              (yaw rate and speed of ODOMETRY against TRUE_POSE; MBOT_IMU's gyro as
//                              an independent cross-check when the log has it)
//  --truth-restamp             truth re-stamped at its constant frame rate (motion capture stamped on
//                              arrival after a bursty link), then the lag measured again
//  --truth-follow-drift        truth re-stamped onto ODOMETRY's clock by its lag measured in 3 s windows
//  --best-fit                  every row also after the least-squares rigid alignment (evo_ape -a)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <lcmtypes/mbot_imu_t.hpp>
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

// The mbot_imu_t gyro (deg/s about z, the Mbot's firmware unit) integrated into a heading-only
// trajectory: an estimate_time_offset reference on the robot's clock that shares nothing with the
// wheel odometry.
std::vector<TimedPose> gyro_heading(const std::vector<std::pair<int64_t, double>>& gyro_z_deg_s) {
  std::vector<TimedPose> out;
  double th = 0;
  for (std::size_t i = 0; i < gyro_z_deg_s.size(); ++i) {
    if (i > 0) {
      const double dt = 1e-6 * static_cast<double>(gyro_z_deg_s[i].first - gyro_z_deg_s[i - 1].first);
      if (dt <= 0) continue;
      th += deg2rad(0.5 * (gyro_z_deg_s[i].second + gyro_z_deg_s[i - 1].second)) * dt;
    }
    out.push_back({gyro_z_deg_s[i].first, {0.0, 0.0, wrap_angle(th)}});
  }
  return out;
}

nlohmann::json offset_json(const TimeOffsetEstimate& e) {
  return {{"valid", e.valid},
          {"offset_s", e.offset_s},
          {"samples", e.samples},
          {"yaw_rate_correlation", e.yaw_rate_correlation},
          {"speed_correlation", e.speed_correlation},
          {"yaw_rate_correlation_at_zero", e.yaw_rate_correlation_at_zero},
          {"speed_correlation_at_zero", e.speed_correlation_at_zero}};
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

void print_row(const std::string& name, const nlohmann::json& j) {
  std::printf("%-40s %6lld poses  mean %7.2f cm  RMSE %7.2f cm  max %7.2f cm  heading mean %6.2f deg  max %6.2f deg\n",
              name.c_str(), static_cast<long long>(j["poses"].get<int64_t>()), 100 * j["mean_m"].get<double>(),
              100 * j["rmse_m"].get<double>(), 100 * j["max_m"].get<double>(), j["mean_heading_deg"].get<double>(),
              j["max_heading_deg"].get<double>());
}

}  // namespace

// One way of reading the truth, scored for the estimate and for odometry (start aligned, and with
// --best-fit also least-squares aligned), as JSON rows "trajectory<suffix>", "odometry<suffix>".
struct Stage {
  std::string key;    // JSON suffix ("" = plain)
  std::string label;  // printed row label
  std::vector<TimedPose> truth;
  int64_t offset_us = 0;
};

int main(int argc, char** argv) {
  CLI::App app{"slam_eval: trajectory error (vs TRUE_POSE, start aligned) and map quality of a slam_main output"};
  std::string dir, log_path, truth_map, offset_arg, traj_arg;
  bool json = false, no_align = false, restamp = false, best_fit = false, follow_drift = false;
  ChannelNames ch;
  app.add_option("DIR", dir, "slam_main --out directory (trajectory.tum, map.map)")->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--log", log_path, "the input log: TRUE_POSE (truth) and ODOMETRY (baseline)")->required()
      ->check(CLI::ExistingFile);
  app.add_option("--truth-map", truth_map, "ground-truth .map: map correlation and coverage")
      ->check(CLI::ExistingFile);
  app.add_option("--truth-time-offset", offset_arg,
                 "ALSO report the errors with truth read this many seconds later than the estimate's time "
                 "(truth stamped late), or 'auto': the lag measured from the motion (ODOMETRY's yaw rate "
                 "and speed against TRUE_POSE's); the plain figures are always reported");
  app.add_flag("--truth-restamp", restamp,
               "ALSO report the errors against the truth re-stamped at its constant frame rate (stamped on "
               "arrival after a bursty link), at the lag measured against ODOMETRY");
  app.add_flag("--truth-follow-drift", follow_drift,
               "ALSO report the errors against the truth re-stamped onto ODOMETRY's clock by its lag measured "
               "in 3 s windows (a drifting lag; applied on the re-stamped truth with --truth-restamp)");
  app.add_flag("--best-fit", best_fit,
               "ALSO report every row after the least-squares rigid alignment (Umeyama; evo_ape -a)");
  app.add_option("--trajectory", traj_arg,
                 "the estimate to score, a TUM file (default DIR/trajectory.tum; e.g. DIR/trajectory_optimized.tum)");
  app.add_flag("--json", json, "print JSON instead of text");
  app.add_flag("--no-align", no_align,
               "score in the log's frame without aligning the start (localization on a map in the truth's "
               "frame, e.g. after --global)");
  add_channel_flags(app, ch);
  CLI11_PARSE(app, argc, argv);

  try {
    const std::string traj_path = traj_arg.empty() ? dir + "/trajectory.tum" : traj_arg;
    if (!fs::exists(traj_path))
      throw std::runtime_error(traj_path + ": missing (made by slam_main in localization or full SLAM mode)");
    const std::vector<TimedPose> est = read_tum(traj_path);
    if (est.empty()) throw std::runtime_error(traj_path + ": no pose in the trajectory (empty file?)");
    std::vector<TimedPose> truth, odom;
    std::vector<std::pair<int64_t, double>> gyro;
    LogReader reader(log_path);
    reader.set_warning_sink([](const std::string& w) { std::cerr << "slam_eval: " << w << "\n"; });
    reader.on<pose_xyt_t>(ch.true_pose, [&](const pose_xyt_t& m, int64_t) { truth.push_back(timed_pose_from_msg(m)); });
    reader.on<odometry_t>(ch.odometry, [&](const odometry_t& m, int64_t) { odom.push_back(timed_pose_from_msg(m)); });
    reader.on<mbot_imu_t>(ch.imu, [&](const mbot_imu_t& m, int64_t) {
      if (std::isfinite(m.gyro[2])) gyro.push_back({m.utime, m.gyro[2]});
    });
    reader.run();
    auto by_time = [](const TimedPose& a, const TimedPose& b) { return a.utime < b.utime; };
    std::stable_sort(truth.begin(), truth.end(), by_time);
    std::stable_sort(odom.begin(), odom.end(), by_time);
    std::stable_sort(gyro.begin(), gyro.end());
    // Repeated stamps (a driver publishing each odometry twice) would give zero-length differences.
    auto unique_times = [](std::vector<TimedPose>& v) {
      v.erase(std::unique(v.begin(), v.end(), [](const TimedPose& a, const TimedPose& b) { return a.utime == b.utime; }),
              v.end());
    };
    unique_times(truth);
    unique_times(odom);
    gyro.erase(std::unique(gyro.begin(), gyro.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
               gyro.end());
    if (truth.empty()) throw std::runtime_error(log_path + ": no " + ch.true_pose + " message (no ground truth)");

    nlohmann::json out;
    out["dir"] = dir;
    out["log"] = log_path;
    out["alignment"] = "start: the estimate (and odometry) moved rigidly so the first pose matches the truth at its time";
    TrajectoryErrorParams p;
    p.align_start = !no_align;
    if (no_align) out["alignment"] = "none: the estimate and odometry as logged, in the truth's frame";
    const std::vector<TimedPose> odom_at_est = resample(odom, est);
    const TrajectoryErrors e = trajectory_errors(est, truth, p);
    if (e.per_pose.empty())
      throw std::runtime_error(traj_path + ": none of its " + std::to_string(est.size()) + " poses lies within the time span of " +
                               ch.true_pose + " in " + log_path + " (a trajectory of another log?)");
    const TrajectoryErrors o = trajectory_errors(odom_at_est, truth, p);
    out["trajectory"] = stats_json(e);
    out["odometry"] = odom.empty() ? nlohmann::json(nullptr) : stats_json(o);

    // The diagnostics of the truth, each its own stage.
    std::vector<std::string> notes;
    std::vector<Stage> stages{{"", "", truth, 0}};
    auto measure_lag = [&](const std::vector<TimedPose>& t, const std::string& what) {
      if (odom.empty()) throw std::runtime_error(log_path + ": no " + ch.odometry + ": cannot measure the truth's lag");
      const TimeOffsetEstimate lag = estimate_time_offset(odom, t);
      if (!lag.valid) throw std::runtime_error("the truth's lag: the odometry does not move enough to measure it");
      char line[256];
      std::snprintf(line, sizeof line,
                    "%s lag %+.3f s from %s (yaw-rate correlation %.3f at 0 -> %.3f, speed %.3f -> %.3f, %lld samples)",
                    what.c_str(), lag.offset_s, ch.odometry.c_str(), lag.yaw_rate_correlation_at_zero,
                    lag.yaw_rate_correlation, lag.speed_correlation_at_zero, lag.speed_correlation,
                    static_cast<long long>(lag.samples));
      notes.push_back(line);
      nlohmann::json j = offset_json(lag);
      j["reference"] = ch.odometry;
      if (gyro.size() > 10) {
        TimeOffsetParams yaw_only;
        yaw_only.use_speed = false;
        const TimeOffsetEstimate g = estimate_time_offset(gyro_heading(gyro), t, yaw_only);
        j["gyro_cross_check"] = offset_json(g);
        if (g.valid) {
          std::snprintf(line, sizeof line, "  cross-check: %s gyro gives %+.3f s (yaw-rate correlation %.3f)",
                        ch.imu.c_str(), g.offset_s, g.yaw_rate_correlation);
          notes.push_back(line);
        }
      }
      return std::make_pair(lag, j);
    };
    if (!offset_arg.empty()) {
      double off = 0;
      if (offset_arg == "auto") {
        const auto [lag, j] = measure_lag(truth, std::string("truth as logged:"));
        out["truth_time_offset_estimate"] = j;
        off = lag.offset_s;
      } else {
        try {
          std::size_t used = 0;
          off = std::stod(offset_arg, &used);
          if (used != offset_arg.size() || !std::isfinite(off) || std::fabs(off) > 100) throw std::invalid_argument("");
        } catch (const std::exception&) {
          throw std::runtime_error("--truth-time-offset " + offset_arg + ": not a number of seconds or 'auto'");
        }
      }
      out["truth_time_offset_s"] = off;
    }
    if (!offset_arg.empty() && (offset_arg == "auto" || out["truth_time_offset_s"].get<double>() != 0.0)) {
      const double off = out["truth_time_offset_s"].get<double>();
      char label[64];
      std::snprintf(label, sizeof label, "(truth %+.3f s%s)", off, offset_arg == "auto" ? ", measured" : "");
      stages.push_back({"_with_offset", label, truth, static_cast<int64_t>(std::llround(off * 1e6))});
    }
    if (restamp) {
      double period = 0;
      std::vector<TimedPose> r = restamp_constant_rate(truth, &period);
      const auto [lag, j] = measure_lag(r, "truth re-stamped at a constant rate:");
      char line[160];
      std::snprintf(line, sizeof line, "truth re-stamped: %zu frames at a constant %.3f ms (%.2f Hz)", r.size(),
                    1e3 * period, period > 0 ? 1.0 / period : 0.0);
      notes.insert(notes.end() - (j.contains("gyro_cross_check") ? 2 : 1), line);
      out["truth_restamp"] = {{"period_s", period}, {"frames", r.size()}, {"offset", j}};
      char label[64];
      std::snprintf(label, sizeof label, "(truth re-stamped %+.3f s)", lag.offset_s);
      stages.push_back({"_restamped", label, std::move(r), static_cast<int64_t>(std::llround(lag.offset_s * 1e6))});
    }
    if (follow_drift) {
      if (odom.empty()) throw std::runtime_error(log_path + ": no " + ch.odometry + ": cannot follow the truth's lag");
      const Stage& last = stages.back();
      ClockDrift drift;
      // The last stage's truth as stamped: a restamped truth keeps its own constant lag in the windows.
      std::vector<TimedPose> followed = follow_clock_drift(odom, last.truth, {}, &drift);
      if (!drift.valid) throw std::runtime_error("--truth-follow-drift: the odometry does not move enough");
      nlohmann::json lags = nlohmann::json::array();
      for (const auto& [t, l] : drift.lag_at) lags.push_back({{"utime", t}, {"lag_s", l}});
      out["truth_drift"] = {{"min_lag_s", drift.min_lag_s}, {"max_lag_s", drift.max_lag_s}, {"windows", lags},
                            {"applied_to", last.key.empty() ? "truth as logged" : last.key}};
      char line[200];
      std::snprintf(line, sizeof line, "truth lag followed in %zu windows of 3 s: %+.3f .. %+.3f s", drift.lag_at.size(),
                    drift.min_lag_s, drift.max_lag_s);
      notes.push_back(line);
      std::string label = last.label.empty() ? "(truth" : last.label.substr(0, last.label.size() - 1);
      label += ", lag followed)";
      stages.push_back({last.key + "_drift", label, std::move(followed), 0});
    }
    std::vector<std::pair<std::string, std::string>> rows;  // label, JSON key, in print order
    for (const Stage& st : stages) {
      for (int fit = 0; fit <= (best_fit ? 1 : 0); ++fit) {
        TrajectoryErrorParams q = p;
        q.truth_time_offset_us = st.offset_us;
        q.best_fit = fit == 1;
        const std::string suffix = st.key + (fit ? "_best_fit" : "");
        const std::string tail = (st.label.empty() ? "" : " " + st.label) + (fit ? " best-fit" : "");
        if (!suffix.empty()) out["trajectory" + suffix] = stats_json(trajectory_errors(est, st.truth, q));
        rows.push_back({"trajectory" + tail, "trajectory" + suffix});
        if (odom.empty()) continue;
        if (!suffix.empty()) out["odometry" + suffix] = stats_json(trajectory_errors(odom_at_est, st.truth, q));
        rows.push_back({(suffix.empty() ? std::string("odometry (baseline)") : "odometry" + tail), "odometry" + suffix});
      }
    }
    out["notes"] = notes;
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
    for (const std::string& n : notes) std::printf("# %s\n", n.c_str());
    for (const auto& [label, key] : rows) print_row(label, out[key]);
    if (out.contains("map"))
      std::printf("map                    correlation %.4f  coverage %.4f  (vs %s)\n",
                  out["map"]["correlation"].get<double>(), out["map"]["coverage"].get<double>(), truth_map.c_str());
    std::printf("evo: evo_ape tum %s/eval/truth.tum %s/eval/trajectory.tum gives the same numbers (plain rows)\n",
                dir.c_str(), dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "slam_eval: " << e.what() << "\n";
    return 1;
  }
}
