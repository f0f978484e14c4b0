#pragma once
// THE viewer's drawing code, shared by the live window and the headless renderer: draws a GuiState into
// a BGR canvas laid out like botlab's botgui (map view on the left, a side panel of layers, traces and
// exploration states on the right, a status line at the bottom). Touches no LCM, window or file.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "botgui/gui_state.hpp"
#include "botgui/input.hpp"
#include "botgui/layers.hpp"
#include "botgui/view_transform.hpp"
#include "slam/moving_laser_scan.hpp"

namespace botlab::gui {

// Colours (BGR). The trace colours follow botlab: TRUE_POSE red, ODOMETRY orange, SLAM_POSE blue.
namespace color {
const cv::Scalar kTrue(0, 0, 230);
const cv::Scalar kOdometry(0, 150, 255);
const cv::Scalar kSlam(230, 40, 0);
const cv::Scalar kLaser(40, 200, 40);
const cv::Scalar kParticle(200, 0, 200);
const cv::Scalar kPath(0, 120, 0);
const cv::Scalar kFrontier(230, 200, 0);
const cv::Scalar kTarget(255, 0, 255);
const cv::Scalar kGoal(120, 0, 160);
const cv::Scalar kOutsideMap(105, 105, 105);
const cv::Scalar kPanel(236, 236, 236);
const cv::Scalar kText(20, 20, 20);
}  // namespace color
cv::Scalar pose_source_color(PoseSource s);

struct DrawStyle {
  int panel_width = 240;             // the side panel, pixels
  int status_height = 40;            // the two status lines at the bottom
  double font_scale = 0.42;          // Hershey simplex
  double robot_size_m = 0.2;         // length of the pose arrows
  double distance_overlay_max_m = 0.5;  // the obstacle-distance overlay fades out at this distance
  double laser_alpha = 0.4;          // opacity of the laser rays
  int min_viewport_px = 64;          // the canvas keeps at least this much map view
};

struct CanvasLayout {
  cv::Rect viewport, panel, status;
};
// Where the parts go on a canvas of the given size.
CanvasLayout canvas_layout(cv::Size canvas, const DrawStyle& style);
// The canvas size for a total width (headless --width): the map view is square.
cv::Size canvas_size_for_width(int width, const DrawStyle& style);

// The world rectangle worth showing: the known cells of the map, the traces, the path, the particles
// (at least min_size_m on a side). Invalid when there is nothing yet.
WorldRect content_bounds(const GuiState& s, bool align_odometry, double min_size_m = 2.0);
// The whole map's rectangle (invalid without a map).
WorldRect map_bounds(const GuiState& s);

// A view that frames the content (or the whole map) of a state in the canvas's map view; a 10 m view
// centred on the origin when there is nothing to show yet.
ViewTransform fitted_view(const GuiState& s, cv::Size canvas, const DrawStyle& style, bool whole_map,
                          bool align_odometry);

class Renderer {
 public:
  explicit Renderer(DrawStyle style = {}) : style_(style) {}
  const DrawStyle& style() const { return style_; }

  // Draws into *canvas (CV_8UC3; created at canvas_size_for_width(1000) when empty). The view's viewport is set to the
  // layout's map view. cursor: viewport pixels (the status line shows what is under it).
  void draw(const GuiState& s, ViewTransform view, const Layers& layers, const Cursor& cursor, cv::Mat* canvas);

 private:
  const cv::Mat& map_image(const GuiState& s, const Layers& layers);
  void draw_map(const GuiState& s, const ViewTransform& v, const Layers& layers, cv::Mat& vp);
  void draw_laser(const GuiState& s, const ViewTransform& v, const Layers& layers, cv::Mat& vp);
  void draw_panel(const GuiState& s, const Layers& layers, cv::Mat& panel) const;
  void draw_status(const GuiState& s, const ViewTransform& v, const Layers& layers, const Cursor& c,
                   cv::Mat& bar) const;
  void draw_help(cv::Mat& vp) const;

  DrawStyle style_;
  // The map composed at cell resolution (grey map, distance overlay, frontier cells), rebuilt on change.
  cv::Mat map_bgr_;
  uint64_t cached_map_version_ = 0, cached_frontier_version_ = 0;
  bool cached_distances_ = false, cached_frontiers_ = false, cached_map_layer_ = false;
  std::vector<WorldRay> rays_;  // reused between frames
};

}  // namespace botlab::gui
