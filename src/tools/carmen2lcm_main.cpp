// carmen2lcm IN.log[.gz] OUT.log: imports a CARMEN text log (FLASER, ROBOTLASER1, ODOM) into an LCM log
// with LIDAR (botlab convention), TRUE_POSE and SLAM_POSE (the logged laser poses) and ODOMETRY
// (logged, or synthesised with the odometry motion model: --odometry-noise).
#include <cstdio>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "common/channels.hpp"
#include "common/lcm_log.hpp"
#include "tools/carmen_import.hpp"
#include "tools/gzip_lines.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Import a CARMEN log (FLASER, ROBOTLASER1, ODOM; plain or gzip) into an LCM log"};
  std::string in_path, out_path, odom_from = "laser", noise;
  botlab::CarmenImportOptions opt;
  botlab::OdometryNoiseParams drift;
  double fov_deg = 180.0;
  bool strict = false, no_true = false, no_slam = false, quiet = false;
  app.add_option("input", in_path, "CARMEN log (.log or .log.gz)")->required();
  app.add_option("output", out_path, "LCM log to write")->required();
  app.add_option("--odometry-from", odom_from,
                 "ODOMETRY source: 'laser' (the odometry pose on each laser line), 'odom' (ODOM lines), 'none'")
      ->check(CLI::IsMember({"laser", "odom", "none"}))->capture_default_str();
  app.add_option("--odometry-noise", noise,
                 "A1,A2,A3,A4: synthesise ODOMETRY from the laser poses with the odometry motion model "
                 "(Probabilistic Robotics table 5.6; variances a1*rot^2+a2*trans^2, a3*trans^2+a4*rot^2) plus "
                 "the drift below");
  app.add_option("--seed", opt.seed, "seed of the synthetic odometry")->capture_default_str();
  app.add_option("--odometry-scale-error", drift.scale_error,
                 "synthetic odometry: distance scale error (0.01 = reads 1% long)")->capture_default_str();
  app.add_option("--odometry-heading-bias", drift.heading_bias_per_m,
                 "synthetic odometry: heading drift, rad per metre travelled")->capture_default_str();
  app.add_option("--sweep-time", opt.sweep_time_s, "seconds the laser takes for one scan, to spread its beam times (0: stamped at once)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  app.add_option("--max-range", opt.max_range_m, "FLASER ranges at or above this (m) become no-returns")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--flaser-fov-deg", fov_deg, "FLASER field of view: beam i at -fov/2 + i*fov/n degrees")
      ->check(CLI::Range(1.0, 360.0))->capture_default_str();
  app.add_flag("--no-true-pose", no_true, "do not write TRUE_POSE");
  app.add_flag("--no-slam-pose", no_slam, "do not write SLAM_POSE");
  app.add_flag("--strict", strict, "stop at the first bad or unknown line (default: skip and count)");
  app.add_flag("-q,--quiet", quiet, "print only errors (no summary, no warnings about skipped lines)");
  botlab::add_channel_flags(app, opt.channels, {botlab::Channel::kLidar, botlab::Channel::kOdometry,
                                                botlab::Channel::kTruePose, botlab::Channel::kSlamPose});
  CLI11_PARSE(app, argc, argv);

  opt.parse.flaser_fov_rad = botlab::deg2rad(fov_deg);
  opt.parse.flaser_start_rad = -opt.parse.flaser_fov_rad / 2;
  opt.odometry_source = odom_from == "odom"   ? botlab::CarmenOdometrySource::kOdomLines
                        : odom_from == "none" ? botlab::CarmenOdometrySource::kNone
                                              : botlab::CarmenOdometrySource::kLaserLines;
  opt.write_true_pose = !no_true;
  opt.write_slam_pose = !no_slam;
  if (!noise.empty()) {
    std::vector<double> a;
    std::stringstream ss(noise);
    std::string tok;
    try {
      while (std::getline(ss, tok, ',')) a.push_back(std::stod(tok));
    } catch (const std::exception&) {
      a.clear();
    }
    if (a.size() != 4 || a[0] < 0 || a[1] < 0 || a[2] < 0 || a[3] < 0) {
      std::cerr << "carmen2lcm: --odometry-noise wants four non-negative numbers A1,A2,A3,A4, got '" << noise << "'\n";
      return 1;
    }
    drift.alpha1 = a[0];
    drift.alpha2 = a[1];
    drift.alpha3 = a[2];
    drift.alpha4 = a[3];
    opt.synthetic_odometry = drift;
  }

  try {
    botlab::GzipLineReader in(in_path);
    // Written to a temporary and renamed when complete: a failed import leaves no log under out_path.
    botlab::LogWriter out(out_path, botlab::LogWriteMode::kAtomic);
    botlab::CarmenImporter importer(opt, out);
    std::string line;
    size_t shown = 0;
    while (in.next(&line)) {
      importer.add_line(line, in_path + ":" + std::to_string(in.line_number()));
      const auto& st = importer.stats();
      for (; shown < st.warnings.size(); ++shown)
        if (!quiet) std::cerr << "carmen2lcm: " << st.warnings[shown] << "\n";
      if (strict && (st.bad > 0 || st.unknown > 0)) {
        std::cerr << "carmen2lcm: stopping (--strict)\n";
        return 1;
      }
    }
    importer.finish();  // the scans still held (a last group sharing one stamp)
    const auto& st = importer.stats();
    for (; shown < st.warnings.size(); ++shown)
      if (!quiet) std::cerr << "carmen2lcm: " << st.warnings[shown] << "\n";
    if (st.scans == 0) {
      std::cerr << "carmen2lcm: " << in_path << ": no laser scans found\n";
      return 1;
    }
    out.close();
    if (quiet) return 0;
    std::printf("%s: %ld lines -> %s\n", in_path.c_str(), static_cast<long>(st.lines), out_path.c_str());
    std::printf("  %s: %ld scans, %d..%d beams, %.3f s .. %.3f s\n", opt.channels.lidar.c_str(),
                static_cast<long>(st.scans), st.min_beams, st.max_beams, st.first_utime * 1e-6,
                st.last_utime * 1e-6);
    std::printf("  %s: %ld%s\n", opt.channels.odometry.c_str(), static_cast<long>(st.odometry),
                opt.synthetic_odometry ? " (synthesised)" : "");
    if (opt.write_true_pose) std::printf("  %s: %ld\n", opt.channels.true_pose.c_str(), static_cast<long>(st.scans));
    if (opt.write_slam_pose) std::printf("  %s: %ld\n", opt.channels.slam_pose.c_str(), static_cast<long>(st.scans));
    if (st.scans_restamped > 0)
      std::printf("  %ld scans shared the previous scan's timestamp: kept in file order, spread between the "
                  "surrounding distinct stamps\n",
                  static_cast<long>(st.scans_restamped));
    std::printf("  skipped: %ld scans and %ld ODOM lines out of time order, %ld bad lines, %ld unknown lines; "
                "%ld lines not imported\n",
                static_cast<long>(st.scans_out_of_order), static_cast<long>(st.odom_out_of_order),
                static_cast<long>(st.bad), static_cast<long>(st.unknown), static_cast<long>(st.ignored));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "carmen2lcm: " << e.what() << "\n";
    return 1;
  }
}
