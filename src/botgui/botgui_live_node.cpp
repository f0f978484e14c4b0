// The live window: subscribes the channels, polls the LCM fd between frames, redraws at ~20 Hz, and turns
// highgui keyboard and mouse events into ViewerInput calls (a right click publishes a goal).
#include <poll.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <deque>
#include <iostream>

#include <lcm/lcm-cpp.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>

#include "botgui/botgui_options.hpp"
#include "botgui/draw.hpp"
#include "botgui/input.hpp"
#include "botgui/lcm_feed.hpp"
#include "common/lcm_convert.hpp"
#include "common/lcm_url.hpp"
#include "common/time_utils.hpp"

namespace botlab::gui {
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

struct RawMouse {
  int event, x, y, flags;
};

void mouse_callback(int event, int x, int y, int flags, void* user) {
  static_cast<std::deque<RawMouse>*>(user)->push_back({event, x, y, flags});
}

// highgui's mouse events -> ViewerInput's (false for events the viewer ignores).
bool translate(const RawMouse& m, MouseEvent* ev, double* notches) {
  *notches = 0.0;
  switch (m.event) {
    case cv::EVENT_MOUSEMOVE: *ev = MouseEvent::kMove; return true;
    case cv::EVENT_LBUTTONDOWN: *ev = MouseEvent::kLeftDown; return true;
    case cv::EVENT_LBUTTONUP: *ev = MouseEvent::kLeftUp; return true;
    case cv::EVENT_RBUTTONDOWN: *ev = MouseEvent::kRightDown; return true;
    case cv::EVENT_MOUSEWHEEL: {
      const int d = cv::getMouseWheelDelta(m.flags);
      *ev = MouseEvent::kWheel;
      *notches = d > 0 ? 1.0 : (d < 0 ? -1.0 : 0.0);
      return true;
    }
    default: return false;
  }
}

// Handles every LCM message waiting on the fd, waiting up to timeout_ms for the first one.
void handle_lcm(lcm::LCM& lcm, int timeout_ms, double budget_s) {
  const double until = monotonic_seconds() + budget_s;
  pollfd pfd{lcm.getFileno(), POLLIN, 0};
  int wait = timeout_ms;
  while (::poll(&pfd, 1, wait) > 0 && (pfd.revents & POLLIN)) {
    if (lcm.handle() != 0) break;
    wait = 0;
    if (monotonic_seconds() > until) break;
  }
}

// True when highgui runs on Qt (its "GUI:" build line names QT), whose viewport zooms on the wheel itself.
bool highgui_is_qt() {
  const std::string info = cv::getBuildInformation();
  const auto gui = info.find("GUI:");
  if (gui == std::string::npos) return false;
  const std::string line = info.substr(gui, info.find('\n', gui) - gui);
  return line.find("QT") != std::string::npos;
}

}  // namespace

int run_live(const BotguiOptions& opt) {
  const std::string url = resolve_lcm_url(opt.lcm_url);
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::cerr << "botgui: cannot open LCM at " << url << "\n";
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  StateModel model;
  LcmFeed feed(lcm, opt.channels, &model);
  Renderer renderer;
  const cv::Size size = canvas_size_for_width(opt.width, renderer.style());
  Layers layers = opt.layers;
  InputParams input_params;
  input_params.wheel_zooms = !highgui_is_qt();
  ViewerInput input(input_params);
  ViewTransform view = fitted_view(model.state(), size, renderer.style(), false, layers.align_odometry);
  cv::Mat canvas(size, CV_8UC3);

  const std::string win = "botgui";
  cv::namedWindow(win, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);  // no Qt toolbar or context menu
  std::deque<RawMouse> mouse;
  cv::setMouseCallback(win, mouse_callback, &mouse);
  std::printf("botgui: listening on %s (h in the window for help)\n", url.c_str());
  std::fflush(stdout);

  const double period = 1.0 / opt.redraw_hz;
  while (!g_stop) {
    const double frame_start = monotonic_seconds();
    handle_lcm(lcm, 0, 0.5 * period);
    for (; !mouse.empty(); mouse.pop_front()) {
      MouseEvent ev;
      double notches = 0.0;
      if (!translate(mouse.front(), &ev, &notches)) continue;
      const InputResult r = input.on_mouse(ev, mouse.front().x, mouse.front().y, notches, &view);
      if (r.goal) {
        const pose_xyt_t goal = pose_to_msg({utime_now(), *r.goal});
        lcm.publish(opt.channels.goal, &goal);
        model.on_goal_sent(*r.goal);
        std::printf("botgui: goal (%.2f, %.2f) sent on %s\n", r.goal->x, r.goal->y, opt.channels.goal.c_str());
        std::fflush(stdout);
      }
    }
    if (input.auto_fit()) view = fitted_view(model.state(), size, renderer.style(), false, layers.align_odometry);
    renderer.draw(model.state(), view, layers, input.cursor(), &canvas);
    cv::imshow(win, canvas);
    const InputResult r = input.on_key(cv::waitKeyEx(1), &layers, &view);
    if (r.quit) break;
    if (r.clear_traces) model.clear_traces();
    if (r.save_screenshot) {
      const std::string path = "botgui-" + std::to_string(utime_now() / 1000) + ".png";
      std::printf("botgui: %s %s\n", cv::imwrite(path, canvas) ? "saved" : "cannot write", path.c_str());
      std::fflush(stdout);
    }
    if (cv::getWindowProperty(win, cv::WND_PROP_AUTOSIZE) < 0) break;  // the window was closed
    // Spend the rest of the frame waiting for messages.
    const double left = period - (monotonic_seconds() - frame_start);
    if (left > 0.001) handle_lcm(lcm, static_cast<int>(left * 1000.0), left);
  }
  cv::destroyAllWindows();
  return 0;
}

}  // namespace botlab::gui
