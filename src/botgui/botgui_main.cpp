// botgui: the viewer. Live (an OpenCV window on the LCM channels) or headless (--log ... --png/--video).
// Its options are all per run (what to show, where to write it, how large): it has no configuration file.
#include <iostream>

#include <CLI/CLI.hpp>

#include "botgui/botgui_options.hpp"

using namespace botlab;
using namespace botlab::gui;

int main(int argc, char** argv) {
  BotguiOptions opt;
  CLI::App app{
      "botgui: the botlab viewer. Without --log it opens a window on the LCM channels (keys: h for help).\n"
      "With --log IN.log [--log SLAM.log ...] it renders headless: --png OUT.png (the state at the end, or\n"
      "at --at SECONDS from the first event) and/or --video OUT.mp4 (the whole log)."};
  add_lcm_url_flag(app, opt.lcm_url);
  add_channel_flags(app, opt.channels,
                    {Channel::kLidar, Channel::kOdometry, Channel::kTruePose, Channel::kSlamPose, Channel::kSlamMap,
                     Channel::kSlamParticles, Channel::kControllerPath, Channel::kExplorationStatus, Channel::kGoal});
  app.add_option("--log", opt.logs, "LCM log to render (repeat to merge logs by time)")->check(CLI::ExistingFile);
  app.add_option("--png", opt.png, "headless: write the state at the end (or --at) to this PNG");
  app.add_option("--video", opt.video, "headless: render the whole log to this video (mp4v; MJPG .avi fallback)");
  app.add_option("--at", opt.at_s, "headless: render the state at this many seconds after the first event")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--fps", opt.fps, "video frames per second of log time")->capture_default_str()
      ->check(CLI::Range(0.5, 120.0));
  app.add_option("--width", opt.width, "canvas width in pixels (the map view is square)")->capture_default_str()
      ->check(CLI::Range(320, 8000));
  app.add_option("--fit", opt.fit, "headless view: 'content' (known map, traces) or 'map' (whole grid)")
      ->capture_default_str()->check(CLI::IsMember({"content", "map"}));
  app.add_option("--redraw-hz", opt.redraw_hz, "live: redraw rate")->capture_default_str()->check(CLI::Range(1.0, 120.0));
  std::vector<std::string> show, hide;
  app.add_option("--show", show, "layers to turn on: " + layer_names())->delimiter(',');
  app.add_option("--hide", hide, "layers to turn off (same names)")->delimiter(',');
  app.add_flag("-q,--quiet", opt.quiet, "headless: no progress bar or messages");
  CLI11_PARSE(app, argc, argv);

  for (const auto& name : show) {
    if (!set_layer(&opt.layers, name, true)) {
      std::cerr << "botgui: --show: unknown layer '" << name << "' (layers: " << layer_names() << ")\n";
      return 2;
    }
  }
  for (const auto& name : hide) {
    if (!set_layer(&opt.layers, name, false)) {
      std::cerr << "botgui: --hide: unknown layer '" << name << "' (layers: " << layer_names() << ")\n";
      return 2;
    }
  }
  if (!opt.logs.empty()) {
    if (opt.png.empty() && opt.video.empty()) {
      std::cerr << "botgui: --log needs --png OUT.png and/or --video OUT.mp4\n";
      return 2;
    }
    return run_headless(opt);
  }
  if (!opt.png.empty() || !opt.video.empty() || opt.at_s) {
    std::cerr << "botgui: --png, --video and --at need --log\n";
    return 2;
  }
  return run_live(opt);
}
