// Headless rendering of logs by the botgui executable: image size, red TRUE_POSE pixels, blue SLAM_POSE
// pixels and black pixels where the map has walls; merging of several logs; --at; video.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "botgui/draw.hpp"
#include "botgui/lcm_log_replay.hpp"
#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "slam/occupancy_grid_msg.hpp"
#include "test_process.hpp"

using namespace botlab;
using namespace botlab::gui;

namespace {

const std::string kBotgui = botlab_test::bin_path("botgui");
const std::string kRealLog = std::string(BOTLAB_SHARED_DIR) + "/botlab/logs/sweep_drive_square_10mx10m_5cm.log";

std::string temp(const std::string& name) { return ::testing::TempDir() + "/botgui_render_" + name; }
bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

int run(const std::string& args) {
  return botlab_test::run_command(kBotgui + " --quiet " + args).status;
}

// A 4 m square room (walls one cell thick at x, y = +-2 m) in a 6 m grid.
OccupancyGrid room_grid() {
  OccupancyGrid g(GridGeometry{-3.0, -3.0, 0.05, 120, 120}, 0);
  for (int y = 20; y < 100; ++y) {
    for (int x = 20; x < 100; ++x) {
      const bool wall = x == 20 || x == 99 || y == 20 || y == 99;
      g(x, y) = wall ? 127 : -100;
    }
  }
  return g;
}

pose_xyt_t pose_at(int64_t t, double x, double y, double th) {
  return pose_to_msg({t, {x, y, th}});
}

// Writes a 4 s run: TRUE_POSE (100 Hz) on a 1 m circle, SLAM_POSE (5 Hz) on a 0.7 m circle, scans, the map.
// With split_path, the SLAM side (map, SLAM_POSE) goes to a second log, as slam_main would write it.
void write_synthetic(const std::string& path, const std::string& split_path = "") {
  LogWriter main_log(path);
  std::unique_ptr<LogWriter> slam_log;
  if (!split_path.empty()) slam_log = std::make_unique<LogWriter>(split_path);
  LogWriter& slam = slam_log ? *slam_log : main_log;
  const int64_t t0 = 1'700'000'000'000'000;
  const occupancy_grid_t map = grid_to_msg(room_grid(), t0);
  for (int i = 0; i <= 400; ++i) {
    const int64_t t = t0 + i * 10'000;
    const double a = 0.8 * 2 * M_PI * i / 400.0;
    main_log.write("TRUE_POSE", t, pose_at(t, std::cos(a), std::sin(a), a + M_PI / 2));
    if (i % 20 == 5) {
      slam.write("SLAM_POSE", t + 1, pose_at(t, 0.7 * std::cos(a), 0.7 * std::sin(a), a + M_PI / 2));
      lidar_t scan;
      scan.utime = t;
      scan.num_ranges = 90;
      for (int k = 0; k < 90; ++k) {
        scan.ranges.push_back(1.5f);
        scan.thetas.push_back(static_cast<float>(2 * M_PI * k / 90));
        scan.times.push_back(t);
        scan.intensities.push_back(0);
      }
      main_log.write("LIDAR", t + 2, scan);
    }
    if (i % 100 == 7) slam.write("SLAM_MAP", t + 3, map);
  }
}

struct Counts {
  int red = 0, blue = 0;
};
// Counts trace-coloured pixels in the map view (the panel's labels use the same colours).
Counts count_colors(const cv::Mat& img) {
  Counts c;
  const cv::Rect vp = canvas_layout(img.size(), DrawStyle{}).viewport;
  for (int y = vp.y; y < vp.y + vp.height; ++y) {
    for (int x = vp.x; x < vp.x + vp.width; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);  // BGR
      if (p[2] > 180 && p[1] < 70 && p[0] < 70) ++c.red;
      if (p[0] > 180 && p[1] < 90 && p[2] < 60) ++c.blue;
    }
  }
  return c;
}

// The fraction of strong wall cells (log-odds >= min_log_odds) drawn dark at their centre, with the view
// the executable uses (fitted to the content at the end of the logs).
double dark_wall_fraction(const cv::Mat& img, const std::vector<std::string>& logs, int min_log_odds) {
  StateModel model;
  LogReplay replay(logs, ChannelNames{}, &model);
  replay.run_to_end();
  const Renderer r;
  const ViewTransform v = fitted_view(model.state(), img.size(), r.style(), false, false);
  const OccupancyGrid& g = *model.state().map;
  int walls = 0, dark = 0;
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      if (g(x, y) < min_log_odds) continue;
      const int px = static_cast<int>(v.world_to_pixel_x(g.geometry().cell_center_x(x)));
      const int py = static_cast<int>(v.world_to_pixel_y(g.geometry().cell_center_y(y)));
      if (px < 0 || py < 0 || px >= v.width() || py >= v.height()) continue;
      ++walls;
      const cv::Vec3b p = img.at<cv::Vec3b>(py, px);
      dark += (p[0] < 60 && p[1] < 60 && p[2] < 60);
    }
  }
  return walls > 0 ? static_cast<double>(dark) / walls : 0.0;
}

}  // namespace

TEST(BotguiRender, SyntheticLogGivesWallsAndBothTraces) {
  const std::string log = temp("synthetic.log"), png = temp("synthetic.png");
  write_synthetic(log);
  ASSERT_EQ(run("--log " + log + " --png " + png + " --width 700"), 0);
  const cv::Mat img = cv::imread(png);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.size(), canvas_size_for_width(700, DrawStyle{}));
  const Counts c = count_colors(img);
  EXPECT_GT(c.red, 300);
  EXPECT_GT(c.blue, 200);
  EXPECT_GT(dark_wall_fraction(img, {log}, 100), 0.9);
}

TEST(BotguiRender, TwoLogsMergeByTimeIntoTheSameImage) {
  const std::string one = temp("one.log"), a = temp("a.log"), b = temp("b.log");
  write_synthetic(one);
  write_synthetic(a, b);
  ASSERT_EQ(run("--log " + one + " --png " + temp("one.png") + " --width 600"), 0);
  ASSERT_EQ(run("--log " + a + " --log " + b + " --png " + temp("ab.png") + " --width 600"), 0);
  const cv::Mat x = cv::imread(temp("one.png")), y = cv::imread(temp("ab.png"));
  ASSERT_FALSE(x.empty());
  ASSERT_EQ(x.size(), y.size());
  EXPECT_EQ(cv::norm(x, y, cv::NORM_INF), 0.0);  // identical: same events in the same order
  // Only the sensor log: no map, no SLAM trace.
  ASSERT_EQ(run("--log " + a + " --png " + temp("a.png") + " --width 600"), 0);
  EXPECT_LT(count_colors(cv::imread(temp("a.png"))).blue, 50);
}

TEST(BotguiRender, AtSecondsShowsTheStateThen) {
  const std::string log = temp("at.log");
  write_synthetic(log);
  ASSERT_EQ(run("--log " + log + " --png " + temp("at1.png") + " --at 1.0 --fit map --width 600"), 0);
  ASSERT_EQ(run("--log " + log + " --png " + temp("end.png") + " --fit map --width 600"), 0);
  const int early = count_colors(cv::imread(temp("at1.png"))).red;
  const int late = count_colors(cv::imread(temp("end.png"))).red;
  EXPECT_GT(early, 50);
  EXPECT_GT(late, 2 * early);  // 1 s of the 4 s circle, against all of it
}

TEST(BotguiRender, BadArgumentsFailWithoutOutput) {
  EXPECT_NE(run("--log /nonexistent.log --png " + temp("x.png") + " 2>/dev/null"), 0);
  const std::string log = temp("bad.log");
  write_synthetic(log);
  EXPECT_NE(run("--log " + log + " 2>/dev/null"), 0);                                  // no --png / --video
  EXPECT_NE(run("--log " + log + " --png " + temp("y.png") + " --hide nolayer 2>/dev/null"), 0);
  std::ofstream(temp("garbage.log")) << "this is not an LCM log";
  EXPECT_NE(run("--log " + temp("garbage.log") + " --png " + temp("z.png") + " 2>/dev/null"), 0);
}

TEST(BotguiRender, VideoOfTheWholeLog) {
  const std::string log = temp("video.log");
  write_synthetic(log);
  const std::string mp4 = temp("video.mp4"), avi = temp("video.avi");
  ASSERT_EQ(run("--log " + log + " --video " + mp4 + " --fps 5 --width 480"), 0);
  const std::string out = exists(mp4) ? mp4 : avi;  // the MJPG fallback when mp4v is missing
  ASSERT_TRUE(exists(out));
  cv::VideoCapture cap(out);
  if (!cap.isOpened()) GTEST_SKIP() << "OpenCV cannot read back " << out;
  int frames = 0;
  cv::Mat frame, last;
  while (cap.read(frame)) {
    ++frames;
    last = frame.clone();
  }
  EXPECT_GE(frames, 20);  // 4 s at 5 fps
  ASSERT_FALSE(last.empty());
  EXPECT_EQ(last.size(), canvas_size_for_width(480, DrawStyle{}));
  EXPECT_GT(count_colors(last).red, 100);
}

TEST(BotguiRender, RealDriveSquareLog) {
  if (!exists(kRealLog)) GTEST_SKIP() << kRealLog << " not present";
  const std::string png = temp("real.png");
  ASSERT_EQ(run("--log " + kRealLog + " --png " + png), 0);
  const cv::Mat img = cv::imread(png);
  ASSERT_EQ(img.size(), canvas_size_for_width(1000, DrawStyle{}));
  const Counts c = count_colors(img);
  EXPECT_GT(c.red, 500) << "TRUE_POSE trace";
  EXPECT_GT(c.blue, 500) << "SLAM_POSE trace";
  EXPECT_GT(dark_wall_fraction(img, {kRealLog}, 100), 0.6);
}

// A shipped log rendered with the slam.log that slam_main wrote from it (skipped until both exist).
TEST(BotguiRender, ShippedLogWithItsSlamRun) {
  const std::string slam_main = botlab_test::bin_path("slam_main");
  const std::string log = std::string(BOTLAB_DATA_DIR) + "/drive_square_10mx10m_5cm.log";
  if (!exists(slam_main) || !exists(log)) GTEST_SKIP() << "needs slam_main and " << log;
  const std::string out = temp("slam_run");
  const std::string cmd = slam_main + " --log " + log + " --out " + out + " --no-progress --quiet";
  ASSERT_EQ(botlab_test::run_command(cmd).status, 0) << cmd;
  const std::string png = temp("slam_run.png");
  ASSERT_EQ(run("--log " + log + " --log " + out + "/slam.log --png " + png + " --hide laser"), 0);
  const cv::Mat img = cv::imread(png);
  ASSERT_EQ(img.size(), canvas_size_for_width(1000, DrawStyle{}));
  const Counts c = count_colors(img);
  EXPECT_GT(c.red, 300) << "TRUE_POSE (drawn wider, under SLAM_POSE)";
  EXPECT_GT(c.blue, 500) << "SLAM_POSE";
  EXPECT_GT(dark_wall_fraction(img, {log, out + "/slam.log"}, 100), 0.9);
}
