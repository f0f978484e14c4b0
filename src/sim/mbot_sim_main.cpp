// mbot_sim: the Mbot simulator.
//   live:      mbot_sim --world FILE [--speed FACTOR] [--seed N] [--initial-pose X Y THETA] [--lcm-url URL]
//   scripted:  mbot_sim --world FILE --drive ROUTE --seed N --out LOG
//   map:       mbot_sim --world FILE --write-map OUT.map [--write-png OUT.png]
// FILE is a world file (data/worlds/README.md) or a .map whose occupied cells are walls. The simulated robot's
// lidar, odometry and drive are in the configuration file (--print-config, config/mbot_sim.yaml).
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/atomic_file.hpp"
#include "common/channels.hpp"
#include "common/config_file.hpp"
#include "common/lcm_url.hpp"
#include "common/time_utils.hpp"
#include "sim/lcm_sim.hpp"
#include "sim/world.hpp"
#include "slam/map_file.hpp"
#include "slam/map_image.hpp"

using namespace botlab;

int main(int argc, char** argv) {
  CLI::App app{"mbot_sim: simulated Mbot (differential drive, spinning lidar, wheel odometry)"};
  std::string world_path, route_path, out_path, map_out, png_out, lcm_url;
  SimParams sim;
  ChannelNames channels;
  double speed = 1.0, duration = 0.0, command_timeout = 0.5, odom_error_scale = 1.0, tail = 1.0;
  std::vector<double> initial;
  bool slam_pose_live = false, no_slam_pose = false, quiet = false;
  // The knobs (lidar, odometry, drive, rates): --config FILE (YAML), --set KEY=VALUE, --print-config.
  ParamSchema schema = sim_param_schema(&sim);
  // The live robot's firmware watchdog; a scripted route commands every step and needs none.
  schema.add("live.command_timeout_s", &command_timeout,
             "live: stop the robot when no motor command came for this many simulated seconds (0: never)",
             non_negative());
  ConfigFlags config;
  config.add_to(app);
  app.add_option("--world", world_path, "world file or .map (occupied cells are walls); required")
      ->check(CLI::ExistingFile);
  app.add_option("--drive", route_path, "scripted mode: drive this route file headless")->check(CLI::ExistingFile);
  app.add_option("--out", out_path, "scripted mode: the LCM log to write");
  app.add_option("--write-map", map_out, "write the ground-truth .map (walls +127, free -127)");
  app.add_option("--write-png", png_out, "write the ground-truth map as a PNG");
  app.add_option("--seed", sim.seed, "random seed")->capture_default_str();
  app.add_option("--speed", speed, "live: simulated seconds per real second")->capture_default_str()->check(CLI::Range(0.01, 1000.0));
  app.add_option("--duration", duration, "live: stop after this many simulated seconds (0 = run until stopped)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_flag("--publish-slam-pose", slam_pose_live, "live: also publish the true pose at each scan end as SLAM_POSE");
  app.add_flag("--no-slam-pose", no_slam_pose, "scripted: do not write SLAM_POSE");
  app.add_option("--tail", tail, "scripted: seconds to keep logging, stopped, after the route ends")->capture_default_str();
  app.add_option("--odometry-error-scale", odom_error_scale,
                 "scale the systematic odometry error (true minus assumed wheel radii and wheelbase; 0 = perfect)")
      ->capture_default_str()->check(CLI::Range(0.0, 100.0));
  app.add_option("--initial-pose", initial, "x y theta: the true start pose in the world (default 0 0 0)")->expected(3);
  app.add_flag("-q,--quiet", quiet, "print only errors");
  add_lcm_url_flag(app, lcm_url);
  add_channel_flags(app, channels,
                    {Channel::kLidar, Channel::kOdometry, Channel::kTruePose, Channel::kSlamPose,
                     Channel::kMotorCommand, Channel::kEncoders, Channel::kTimesync});
  CLI11_PARSE(app, argc, argv);
  if (const auto status = config.exit_status(schema, "mbot_sim")) return *status;
  if (world_path.empty()) {
    std::fprintf(stderr, "mbot_sim: --world is required\n");
    return 2;
  }
  if (!initial.empty()) sim.start_pose = {initial[0], initial[1], initial[2]};

  scale_odometry_error(&sim.odometry, odom_error_scale);

  try {
    const World world = load_world(world_path);
    if (world.disc_collides(sim.start_pose.x, sim.start_pose.y, sim.drive.robot_radius)) {
      std::fprintf(stderr, "mbot_sim: %s: the robot's start (%.2f, %.2f) overlaps a wall\n", world_path.c_str(),
                   sim.start_pose.x, sim.start_pose.y);
      return 2;
    }
    if (!map_out.empty()) save_map(map_out, world.ground_truth());
    if (!png_out.empty()) {
      // Encoded in memory and written atomically, every write checked (imwrite reports no full disk).
      std::vector<uint8_t> png;
      if (!cv::imencode(".png", map_to_gray(world.ground_truth()), png)) {
        std::fprintf(stderr, "mbot_sim: %s: cannot encode the PNG\n", png_out.c_str());
        return 1;
      }
      write_file_atomic(png_out, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    }
    if (!route_path.empty()) {
      if (out_path.empty()) {
        std::fprintf(stderr, "mbot_sim: --drive needs --out LOG\n");
        return 2;
      }
      const Route route = load_route(route_path);
      ScriptedOptions opt;
      opt.out_path = out_path;
      opt.channels = channels;
      opt.events.slam_pose = !no_slam_pose;
      opt.tail_s = tail;
      const double t0 = monotonic_seconds();
      const ScriptedResult r = run_scripted(world, route, sim, opt);
      const double wall = monotonic_seconds() - t0;
      if (!quiet || !r.ok) {
        const Pose2D& t = r.final_true.pose;
        const Pose2D& od = r.final_odometry.pose;
        std::printf("%s: %.1f s simulated in %.2f s, %d scans, %.2f m driven, %d collisions\n", out_path.c_str(),
                    r.sim_seconds, wall, r.scans, r.distance_m, r.collisions);
        std::printf("final TRUE_POSE (%.3f, %.3f, %.1f deg), ODOMETRY (%.3f, %.3f, %.1f deg): odometry ends %.3f m "
                    "and %.1f deg from the truth (max gap %.3f m)\n",
                    t.x, t.y, t.theta * 180 / M_PI, od.x, od.y, od.theta * 180 / M_PI,
                    distance(relative(sim.start_pose, t), od),
                    std::abs(angle_diff(od.theta, relative(sim.start_pose, t).theta)) * 180 / M_PI,
                    r.max_odometry_error_m);
      }
      if (!r.ok) {
        std::fprintf(stderr, "mbot_sim: %s\n", r.message.c_str());
        return 3;
      }
      return 0;
    }
    if (!out_path.empty()) {
      std::fprintf(stderr, "mbot_sim: --out needs --drive ROUTE\n");
      return 2;
    }
    if (!map_out.empty() || !png_out.empty()) return 0;
    LiveOptions live;
    live.lcm_url = resolve_lcm_url(lcm_url);
    live.channels = channels;
    live.events.slam_pose = slam_pose_live;
    live.speed = speed;
    live.duration_s = duration;
    live.verbose = !quiet;
    sim.command_timeout_s = command_timeout;
    return run_live(world, sim, live);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mbot_sim: %s\n", e.what());
    return 2;
  }
}
