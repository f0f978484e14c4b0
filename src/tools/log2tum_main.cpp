// log2tum LOG --channel TRUE_POSE OUT.tum: exports a pose channel (pose_xyt_t or odometry_t: the same
// fields and fingerprint) of an LCM log as a TUM trajectory (evo_ape / evo_rpe read it).
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>

#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "common/tum.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Export a pose channel (pose_xyt_t / odometry_t) of an LCM log as a TUM trajectory"};
  std::string log_path, out_path, channel = "TRUE_POSE";
  bool log_time = false;
  app.add_option("log", log_path, "LCM log file")->required();
  app.add_option("output", out_path, "TUM file to write (timestamp x y z qx qy qz qw)")->required();
  app.add_option("--channel", channel, "pose channel to export (TRUE_POSE, SLAM_POSE, ODOMETRY, ...)")
      ->capture_default_str();
  app.add_flag("--log-time", log_time, "stamp poses with the log's event times instead of the messages' utime");
  CLI11_PARSE(app, argc, argv);
  try {
    botlab::LogReader reader(log_path);
    std::vector<botlab::TimedPose> poses;
    // odometry_t has pose_xyt_t's fields and fingerprint: one decoder serves both.
    reader.on<pose_xyt_t>(channel, [&](const pose_xyt_t& m, int64_t ts) {
      botlab::TimedPose p = botlab::timed_pose_from_msg(m);
      if (log_time) p.utime = ts;
      poses.push_back(p);
    });
    const auto& st = reader.run();
    if (poses.empty()) {
      std::cerr << "log2tum: " << log_path << ": no pose messages on channel " << channel << " ("
                << st.wrong_type << " of another type)\n";
      return 1;
    }
    botlab::write_tum(out_path, poses);
    std::cout << out_path << ": " << poses.size() << " poses of " << channel << ", "
              << (poses.back().utime - poses.front().utime) * 1e-6 << " s\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "log2tum: " << e.what() << "\n";
    return 1;
  }
}
