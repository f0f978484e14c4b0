// The live window under Xvfb: starts Xvfb on a free display and botgui on it, publishes a map and poses on
// this test's own LCM port, and checks a screenshot of the window (xwd) shows the walls black and the
// SLAM_POSE trace blue; then a scripted right click (xdotool) must publish a goal at the clicked point.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "botgui/draw.hpp"
#include "botgui/state_model.hpp"
#include "botgui_xwd.hpp"
#include "common/lcm_convert.hpp"
#include "slam/occupancy_grid_msg.hpp"
#include "test_process.hpp"

using namespace botlab;
using namespace botlab::gui;
using namespace std::chrono_literals;

namespace {

const std::string kBotgui = botlab_test::bin_path("botgui");
const std::string kUrl = "udpm://239.255.76.67:7741?ttl=0";  // this test's own port
constexpr int kWidth = 800;

bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}
std::string temp(const std::string& name) { return ::testing::TempDir() + "/botgui_window_" + name; }

// A 3 m square room: walls at x, y = +-1.5 m in a 5 m grid.
OccupancyGrid room_grid() {
  OccupancyGrid g(GridGeometry{-2.5, -2.5, 0.05, 100, 100}, 0);
  for (int y = 20; y < 80; ++y) {
    for (int x = 20; x < 80; ++x) g(x, y) = (x == 20 || x == 79 || y == 20 || y == 79) ? 127 : -90;
  }
  return g;
}

// Starts Xvfb on the first free display from 93; returns the display number (-1 if none started).
int start_xvfb(std::unique_ptr<botlab_test::ChildProcess>* guard) {
  for (int n = 93; n < 140; ++n) {
    if (exists("/tmp/.X" + std::to_string(n) + "-lock") || exists("/tmp/.X11-unix/X" + std::to_string(n))) continue;
    auto xvfb = std::make_unique<botlab_test::ChildProcess>(
        std::vector<std::string>{"/usr/bin/Xvfb", ":" + std::to_string(n), "-screen", "0", "1024x768x24", "-nolisten",
                                 "tcp"},
        std::vector<std::string>{}, temp("xvfb.log"));
    for (int i = 0; i < 100 && xvfb->alive(); ++i) {
      if (exists("/tmp/.X11-unix/X" + std::to_string(n))) {
        *guard = std::move(xvfb);
        // The socket appears before the server takes clients: wait until xdpyinfo gets an answer.
        const std::string probe = "xdpyinfo -display :" + std::to_string(n) + " >/dev/null 2>&1";
        for (int k = 0; k < 50 && botlab_test::run_command(probe).status != 0; ++k) std::this_thread::sleep_for(100ms);
        return n;
      }
      std::this_thread::sleep_for(50ms);
    }
    xvfb->stop();  // lost a race for this display: try the next
  }
  return -1;
}

std::string tool(const std::string& name) {
  for (const std::string dir : {"/usr/bin/", "/usr/local/bin/", "/bin/"}) {
    if (exists(dir + name)) return dir + name;
  }
  return "";
}

struct GoalListener {
  std::optional<pose_xyt_t> goal;
  void on_goal(const lcm::ReceiveBuffer*, const std::string&, const pose_xyt_t* m) { goal = *m; }
};

}  // namespace

TEST(BotguiWindow, ScreenshotShowsThePublishedMapAndPoseAndARightClickSendsAGoal) {
  const std::string xwd = tool("xwd"), xdotool = tool("xdotool");
  if (!exists("/usr/bin/Xvfb") || xwd.empty()) GTEST_SKIP() << "needs Xvfb and xwd (scripts/setup.sh installs them)";
  ASSERT_TRUE(exists(kBotgui));
  std::unique_ptr<botlab_test::ChildProcess> xvfb, viewer;  // ended (by pid) however the test ends
  const int display = start_xvfb(&xvfb);
  ASSERT_GE(display, 0) << "could not start Xvfb";
  const std::string disp = ":" + std::to_string(display);
  const std::string runtime = ::testing::TempDir() + "/botgui_window_xdg";
  ::mkdir(runtime.c_str(), 0700);
  viewer = std::make_unique<botlab_test::ChildProcess>(
      std::vector<std::string>{kBotgui, "--lcm-url", kUrl, "--width", std::to_string(kWidth)},
      std::vector<std::string>{"DISPLAY=" + disp, "XDG_RUNTIME_DIR=" + runtime, "ASAN_OPTIONS=detect_leaks=0"},
      temp("botgui.log"));
  ASSERT_TRUE(viewer->started());

  lcm::LCM lcm(kUrl);
  ASSERT_TRUE(lcm.good());
  GoalListener listener;
  lcm.subscribe("MOTION_PLANNER_GOAL", &GoalListener::on_goal, &listener);
  const OccupancyGrid grid = room_grid();
  const occupancy_grid_t map_msg = grid_to_msg(grid, 1);

  // The view the window fits itself to: the known cells of the map (the poses stay inside the room).
  StateModel expected;
  expected.on_map(map_msg);
  const Renderer renderer;
  const cv::Size canvas = canvas_size_for_width(kWidth, renderer.style());
  const ViewTransform view = fitted_view(expected.state(), canvas, renderer.style(), false, false);

  // Publish until a screenshot shows the walls and the blue trace (UDP: the first messages may be missed).
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  const std::string shot = temp("shot.xwd");
  bool shown = false;
  double dark_fraction = 0.0;
  int blue = 0, step = 0;
  cv::Mat img;
  while (!shown && std::chrono::steady_clock::now() < deadline) {
    ASSERT_TRUE(viewer->alive()) << "botgui exited; see " << temp("botgui.log");
    lcm.publish("SLAM_MAP", &map_msg);
    for (int k = 0; k < 5; ++k, ++step) {
      const double x = -1.0 + 0.02 * (step % 100);
      const pose_xyt_t p = pose_to_msg({1000000 + 20000 * step, {x, 0.5, 0.0}});
      lcm.publish("SLAM_POSE", &p);
    }
    std::this_thread::sleep_for(100ms);
    if (step % 25 != 0) continue;
    const std::string cmd = xwd + " -silent -display " + disp + " -name botgui -out " + shot + " 2>/dev/null";
    if (botlab_test::run_command(cmd).status != 0) continue;  // the window may not be mapped yet
    std::string error;
    if (!botlab::test::read_xwd(shot, &img, &error) || img.size() != canvas) continue;
    int walls = 0, dark = 0;
    for (int y = 0; y < grid.height(); ++y) {
      for (int x = 0; x < grid.width(); ++x) {
        if (grid(x, y) <= 0) continue;
        const int px = static_cast<int>(view.world_to_pixel_x(grid.geometry().cell_center_x(x)));
        const int py = static_cast<int>(view.world_to_pixel_y(grid.geometry().cell_center_y(y)));
        const cv::Vec3b c = img.at<cv::Vec3b>(py, px);
        ++walls;
        dark += c[0] < 50 && c[1] < 50 && c[2] < 50;
      }
    }
    dark_fraction = static_cast<double>(dark) / walls;
    blue = 0;
    const cv::Rect vp = canvas_layout(canvas, renderer.style()).viewport;
    for (int y = vp.y; y < vp.br().y; ++y) {
      for (int x = vp.x; x < vp.br().x; ++x) {
        const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
        blue += c[0] > 180 && c[1] < 90 && c[2] < 60;
      }
    }
    shown = dark_fraction > 0.95 && blue > 300;
  }
  EXPECT_TRUE(shown) << "walls dark: " << dark_fraction << ", blue pixels: " << blue << " (screenshot " << shot << ")";
  EXPECT_EQ(img.size(), canvas);
  // The blue pixels (trace and arrow) lie on the published line y = 0.5 m.
  double row_sum = 0.0;
  int n = 0;
  if (!img.empty()) {
    for (int y = 0; y < view.height(); ++y) {
      for (int x = 0; x < view.width(); ++x) {
        const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
        if (c[0] > 180 && c[1] < 90 && c[2] < 60) row_sum += y, ++n;
      }
    }
  }
  ASSERT_GT(n, 0);
  EXPECT_NEAR(row_sum / n, view.world_to_pixel_y(0.5), 6.0);

  if (xdotool.empty()) GTEST_SKIP() << "xdotool missing: the right click is not tested";
  const double gx = 0.75, gy = -0.6;
  const int cx = static_cast<int>(view.world_to_pixel_x(gx)), cy = static_cast<int>(view.world_to_pixel_y(gy));
  const std::string click = "DISPLAY=" + disp + " " + xdotool + " search --name '^botgui$' mousemove --window %1 " +
                            std::to_string(cx) + " " + std::to_string(cy) + " click 3 >/dev/null 2>&1";
  const auto goal_deadline = std::chrono::steady_clock::now() + 10s;
  for (int tries = 0; !listener.goal && std::chrono::steady_clock::now() < goal_deadline; ++tries) {
    if (tries % 10 == 0) {
      EXPECT_EQ(botlab_test::run_command(click).status, 0);
    }
    lcm.handleTimeout(100);
  }
  ASSERT_TRUE(listener.goal) << "no goal on MOTION_PLANNER_GOAL after a right click";
  const double px_m = 1.0 / view.pixels_per_meter();
  EXPECT_NEAR(listener.goal->x, gx, 2 * px_m);
  EXPECT_NEAR(listener.goal->y, gy, 2 * px_m);
}
