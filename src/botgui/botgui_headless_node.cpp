// Headless rendering: replays logs into the viewer's state model and writes a PNG and/or a video with
// the same drawing code as the window. Needs no display.
#include <cstdio>
#include <iostream>
#include <string_view>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "botgui/botgui_options.hpp"
#include "botgui/draw.hpp"
#include "botgui/lcm_log_replay.hpp"
#include "common/atomic_file.hpp"
#include "common/progress_bar.hpp"
#include "common/time_utils.hpp"

namespace botlab::gui {
namespace {

std::string replace_extension(const std::string& path, const std::string& ext) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + ext;
  return path.substr(0, dot) + ext;
}

// The view at the end of the logs (the video keeps one view for all frames, so nothing jumps), and the
// time of the last event (for the progress bar).
ViewTransform final_view(const BotguiOptions& opt, const Renderer& renderer, cv::Size size, int64_t* end_utime) {
  StateModel model;
  LogReplay replay(opt.logs, opt.channels, &model);
  replay.run_to_end();
  *end_utime = replay.last_fed_utime();
  return fitted_view(model.state(), size, renderer.style(), opt.fit == "map", opt.layers.align_odometry);
}

// Every log must hold events: a file that is not an LCM log reads as none.
void check_logs_have_events(const BotguiOptions& opt) {
  StateModel model;
  LogReplay replay(opt.logs, opt.channels, &model);
  replay.first_utime();  // reads up to the first event of each log
  const std::vector<LogReadStats> stats = replay.stats();
  for (std::size_t i = 0; i < stats.size(); ++i) {
    if (stats[i].events == 0) throw std::runtime_error(opt.logs[i] + ": no LCM events (empty, or not an LCM log)");
  }
}

int write_png(const BotguiOptions& opt, Renderer& renderer, cv::Size size) {
  StateModel model;
  LogReplay replay(opt.logs, opt.channels, &model);
  const int64_t t0 = replay.first_utime();
  if (opt.at_s) {
    replay.run_until(t0 + seconds_to_utime(*opt.at_s));
  } else {
    replay.run_to_end();
  }
  const ViewTransform view =
      fitted_view(model.state(), size, renderer.style(), opt.fit == "map", opt.layers.align_odometry);
  cv::Mat canvas(size, CV_8UC3);
  renderer.draw(model.state(), view, opt.layers, Cursor{}, &canvas);
  // Encoded in memory, then written atomically with every write checked (imwrite reports no full disk).
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", canvas, png)) {
    std::cerr << "botgui: " << opt.png << ": cannot encode the PNG\n";
    return 1;
  }
  write_file_atomic(opt.png, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  if (!opt.quiet) {
    std::printf("botgui: wrote %s (%dx%d) at t = %.2f s, %lld messages\n", opt.png.c_str(), size.width, size.height,
                utime_to_seconds(replay.last_fed_utime() - t0), static_cast<long long>(model.state().messages));
  }
  return 0;
}

int write_video(const BotguiOptions& opt, Renderer& renderer, cv::Size size) {
  int64_t t_end = 0;
  const ViewTransform view = final_view(opt, renderer, size, &t_end);
  std::string path = opt.video;
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), opt.fps, size);
  if (!writer.isOpened()) {
    path = replace_extension(opt.video, ".avi");
    std::cerr << "botgui: cannot write " << opt.video << " with the mp4v codec; writing MJPG to " << path << "\n";
    writer.open(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), opt.fps, size);
    if (!writer.isOpened()) {
      std::cerr << "botgui: cannot write " << path << " either\n";
      return 1;
    }
  }
  StateModel model;
  LogReplay replay(opt.logs, opt.channels, &model);
  const int64_t t0 = replay.first_utime();
  const int64_t frame_us = seconds_to_utime(1.0 / opt.fps);
  cv::Mat canvas(size, CV_8UC3);
  int frames = 0;
  int64_t next = 0;
  ProgressBar bar(!opt.quiet);
  for (int64_t t = t0; replay.next_time(&next); t += frame_us) {
    replay.run_until(t);
    renderer.draw(model.state(), view, opt.layers, Cursor{}, &canvas);
    writer.write(canvas);
    ++frames;
    if (t_end > t0) bar.update(static_cast<double>(t - t0) / static_cast<double>(t_end - t0), frames, "frames");
  }
  renderer.draw(model.state(), view, opt.layers, Cursor{}, &canvas);  // the final state
  writer.write(canvas);
  ++frames;
  writer.release();
  bar.update(1.0, frames, "frames");
  bar.done();
  if (!opt.quiet) {
    std::printf("botgui: wrote %s (%dx%d, %d frames at %.1f fps, %.2f s of log)\n", path.c_str(), size.width,
                size.height, frames, opt.fps, utime_to_seconds(replay.last_fed_utime() - t0));
  }
  return 0;
}

}  // namespace

int run_headless(const BotguiOptions& opt) {
  try {
    Renderer renderer;
    const cv::Size size = canvas_size_for_width(opt.width, renderer.style());
    check_logs_have_events(opt);
    if (!opt.png.empty()) {
      if (const int rc = write_png(opt, renderer, size)) return rc;
    }
    if (!opt.video.empty()) {
      if (const int rc = write_video(opt, renderer, size)) return rc;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "botgui: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace botlab::gui
