#include "botgui/draw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

#include "botgui/state_model.hpp"
#include "common/time_utils.hpp"
#include "slam/distance_field.hpp"
#include "slam/map_image.hpp"

namespace botlab::gui {
namespace {

constexpr int kShift = 4;                 // sub-pixel bits for OpenCV drawing
constexpr double kSubpixel = 1 << kShift;
constexpr double kMaxCoord = 1e6;         // keeps far-away points from overflowing int coordinates

// Continuous viewport coordinates -> OpenCV's fixed-point coordinates (pixel centres at integers).
cv::Point to_cv(const ViewTransform& v, double wx, double wy) {
  const double px = std::clamp(v.world_to_pixel_x(wx) - 0.5, -kMaxCoord, kMaxCoord);
  const double py = std::clamp(v.world_to_pixel_y(wy) - 0.5, -kMaxCoord, kMaxCoord);
  return {static_cast<int>(std::lround(px * kSubpixel)), static_cast<int>(std::lround(py * kSubpixel))};
}

void put_text(cv::Mat& img, const std::string& text, cv::Point at, double scale, const cv::Scalar& c,
              int thickness = 1) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, c, thickness, cv::LINE_AA);
}

int text_width(const std::string& text, double scale) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
}

std::string fmt(const char* f, double a, double b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

std::string fmt_pose(const Pose2D& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", p.x, p.y, p.theta);
  return buf;
}

bool trace_visible(const Layers& l, PoseSource s) {
  switch (s) {
    case PoseSource::kTrue: return l.trace_true;
    case PoseSource::kOdometry: return l.trace_odometry;
    case PoseSource::kSlam: return l.trace_slam;
  }
  return false;
}

// A filled arrowhead triangle at a pose, outlined in black so it reads on any background.
void draw_pose_arrow(cv::Mat& vp, const ViewTransform& v, const Pose2D& p, double size_m, const cv::Scalar& c) {
  const double ct = std::cos(p.theta), st = std::sin(p.theta);
  const double len = std::max(size_m, 12.0 / v.pixels_per_meter());  // never smaller than 12 px
  const double half = 0.45 * len;
  const cv::Point pts[3] = {to_cv(v, p.x + ct * len * 0.6, p.y + st * len * 0.6),
                            to_cv(v, p.x - ct * len * 0.4 - st * half, p.y - st * len * 0.4 + ct * half),
                            to_cv(v, p.x - ct * len * 0.4 + st * half, p.y - st * len * 0.4 - ct * half)};
  cv::fillConvexPoly(vp, pts, 3, c, cv::LINE_AA, kShift);
  const cv::Point* poly[1] = {pts};
  const int npts[1] = {3};
  cv::polylines(vp, poly, npts, 1, true, cv::Scalar(0, 0, 0), 1, cv::LINE_AA, kShift);
}

void draw_trace(cv::Mat& vp, const ViewTransform& v, const std::vector<Pose2D>& trace, const Pose2D& frame,
                const cv::Scalar& c, int thickness) {
  if (trace.size() < 2) return;
  std::vector<cv::Point> pts;
  pts.reserve(trace.size());
  for (const Pose2D& p : trace) {
    const Pose2D w = compose(frame, p);
    pts.push_back(to_cv(v, w.x, w.y));
  }
  cv::polylines(vp, pts, false, c, thickness, cv::LINE_AA, kShift);
}

void draw_marker_cross(cv::Mat& vp, const ViewTransform& v, double x, double y, const cv::Scalar& c, int r_px) {
  const cv::Point p = to_cv(v, x, y);
  const int r = r_px << kShift;
  cv::circle(vp, p, r, c, 2, cv::LINE_AA, kShift);
  cv::line(vp, p + cv::Point(-r, 0), p + cv::Point(r, 0), c, 2, cv::LINE_AA, kShift);
  cv::line(vp, p + cv::Point(0, -r), p + cv::Point(0, r), c, 2, cv::LINE_AA, kShift);
}

void draw_scale_bar(cv::Mat& vp, const ViewTransform& v, double font_scale) {
  // The largest of 0.1, 0.2, 0.5, 1, 2, 5 ... metres that fits in ~120 px.
  double m = 0.1;
  for (double cand : {0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
    if (cand * v.pixels_per_meter() <= 120.0) m = cand;
  }
  const int len = static_cast<int>(std::lround(m * v.pixels_per_meter()));
  const cv::Point a(12, vp.rows - 14), b(12 + len, vp.rows - 14);
  cv::line(vp, a, b, cv::Scalar(0, 0, 0), 3);
  cv::line(vp, a + cv::Point(0, -5), a + cv::Point(0, 5), cv::Scalar(0, 0, 0), 2);
  cv::line(vp, b + cv::Point(0, -5), b + cv::Point(0, 5), cv::Scalar(0, 0, 0), 2);
  put_text(vp, m >= 1.0 ? fmt("%.0f m", m, 0) : fmt("%.1f m", m, 0), a + cv::Point(0, -9), font_scale,
           cv::Scalar(0, 0, 0));
}

}  // namespace

cv::Scalar pose_source_color(PoseSource s) {
  switch (s) {
    case PoseSource::kTrue: return color::kTrue;
    case PoseSource::kOdometry: return color::kOdometry;
    case PoseSource::kSlam: return color::kSlam;
  }
  return color::kText;
}

CanvasLayout canvas_layout(cv::Size canvas, const DrawStyle& style) {
  const int panel = std::clamp(style.panel_width, 0, std::max(0, canvas.width - style.min_viewport_px));
  const int status = std::clamp(style.status_height, 0, std::max(0, canvas.height - style.min_viewport_px));
  CanvasLayout l;
  l.viewport = cv::Rect(0, 0, std::max(1, canvas.width - panel), std::max(1, canvas.height - status));
  l.panel = cv::Rect(l.viewport.width, 0, panel, l.viewport.height);
  l.status = cv::Rect(0, l.viewport.height, canvas.width, status);
  return l;
}

cv::Size canvas_size_for_width(int width, const DrawStyle& style) {
  const int w = std::max(width, style.panel_width + style.min_viewport_px);
  return {w, w - style.panel_width + style.status_height};
}

WorldRect map_bounds(const GuiState& s) {
  if (!s.map) return {};
  const GridGeometry& g = s.map->geometry();
  return {g.origin_x, g.origin_y, g.origin_x + g.width_m(), g.origin_y + g.height_m()};
}

WorldRect content_bounds(const GuiState& s, bool align_odometry, double min_size_m) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto add = [&](double x, double y) {
    x0 = std::min(x0, x); y0 = std::min(y0, y); x1 = std::max(x1, x); y1 = std::max(y1, y);
  };
  if (s.map) {
    const OccupancyGrid& m = *s.map;
    const GridGeometry& g = m.geometry();
    int cx0 = g.width, cy0 = g.height, cx1 = -1, cy1 = -1;
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        if (m(x, y) == 0) continue;
        cx0 = std::min(cx0, x); cx1 = std::max(cx1, x); cy0 = std::min(cy0, y); cy1 = std::max(cy1, y);
      }
    }
    if (cx1 >= 0) {
      add(g.origin_x + cx0 * g.meters_per_cell, g.origin_y + cy0 * g.meters_per_cell);
      add(g.origin_x + (cx1 + 1) * g.meters_per_cell, g.origin_y + (cy1 + 1) * g.meters_per_cell);
    }
  }
  const Pose2D odo_frame = odometry_display_transform(s, align_odometry);
  for (int i = 0; i < kNumPoseSources; ++i) {
    const Pose2D frame = (i == static_cast<int>(PoseSource::kOdometry)) ? odo_frame : Pose2D{};
    for (const Pose2D& p : s.poses[i].trace) {
      const Pose2D w = compose(frame, p);
      add(w.x, w.y);
    }
  }
  for (const Pose2D& p : s.path) add(p.x, p.y);
  if (x1 < x0) return {};
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  const double hw = 0.5 * std::max(x1 - x0, min_size_m), hh = 0.5 * std::max(y1 - y0, min_size_m);
  return {cx - hw, cy - hh, cx + hw, cy + hh};
}

ViewTransform fitted_view(const GuiState& s, cv::Size canvas, const DrawStyle& style, bool whole_map,
                          bool align_odometry) {
  const CanvasLayout lay = canvas_layout(canvas, style);
  ViewTransform v(lay.viewport.width, lay.viewport.height, 0.0, 0.0, 1.0);
  WorldRect r = whole_map ? map_bounds(s) : content_bounds(s, align_odometry);
  if (!r.valid()) r = {-5.0, -5.0, 5.0, 5.0};
  v.fit(r);
  return v;
}

const cv::Mat& Renderer::map_image(const GuiState& s, const Layers& layers) {
  const bool fresh = s.map_version == cached_map_version_ && s.frontier_version == cached_frontier_version_ &&
                     layers.distances == cached_distances_ && layers.frontiers == cached_frontiers_ &&
                     layers.map == cached_map_layer_ && !map_bgr_.empty();
  if (fresh) return map_bgr_;
  const OccupancyGrid& grid = *s.map;
  const GridGeometry& g = grid.geometry();
  if (layers.map) {
    cv::cvtColor(map_to_gray(grid), map_bgr_, cv::COLOR_GRAY2BGR);
  } else {
    map_bgr_.create(g.height, g.width, CV_8UC3);
    map_bgr_.setTo(cv::Scalar(127, 127, 127));
  }
  if (layers.distances) {
    // Colour the free cells by their distance to the nearest obstacle (red near, fading to none).
    DistanceFieldParams dp;
    dp.max_distance_m = static_cast<float>(style_.distance_overlay_max_m);
    const DistanceField df(grid, dp);
    if (!df.empty_of_obstacles()) {
      for (int y = 0; y < g.height; ++y) {
        cv::Vec3b* row = map_bgr_.ptr<cv::Vec3b>(g.height - 1 - y);
        for (int x = 0; x < g.width; ++x) {
          if (grid(x, y) >= 0) continue;  // only free cells: the overlay shows room to move
          const double closeness = 1.0 - df(x, y) / style_.distance_overlay_max_m;
          if (closeness <= 0.0) continue;
          const double a = 0.75 * closeness;
          cv::Vec3b& px = row[x];
          px = cv::Vec3b(static_cast<uint8_t>(px[0] * (1 - a) + 40 * a), static_cast<uint8_t>(px[1] * (1 - a) + 60 * a),
                         static_cast<uint8_t>(px[2] * (1 - a) + 255 * a));
        }
      }
    }
  }
  if (layers.frontiers) {
    const cv::Vec3b fc(static_cast<uint8_t>(color::kFrontier[0]), static_cast<uint8_t>(color::kFrontier[1]),
                       static_cast<uint8_t>(color::kFrontier[2]));
    for (const CellIndex& c : s.frontier_cells) {
      if (g.contains(c)) map_bgr_.at<cv::Vec3b>(g.height - 1 - c.y, c.x) = fc;
    }
  }
  cached_map_version_ = s.map_version;
  cached_frontier_version_ = s.frontier_version;
  cached_distances_ = layers.distances;
  cached_frontiers_ = layers.frontiers;
  cached_map_layer_ = layers.map;
  return map_bgr_;
}

void Renderer::draw_map(const GuiState& s, const ViewTransform& v, const Layers& layers, cv::Mat& vp) {
  vp.setTo(color::kOutsideMap);
  if (!s.map || s.map->num_cells() == 0) return;
  const cv::Mat& img = map_image(s, layers);
  const GridGeometry& g = s.map->geometry();
  // Image pixel (c, r) is cell (c, height-1-r); its centre maps to viewport pixel centre (integer coords).
  const double k = g.meters_per_cell * v.pixels_per_meter();
  const double bx = v.world_to_pixel_x(g.origin_x + 0.5 * g.meters_per_cell) - 0.5;
  const double by = v.world_to_pixel_y(g.origin_y + (g.height - 0.5) * g.meters_per_cell) - 0.5;
  const cv::Matx23d m(k, 0, bx, 0, k, by);
  cv::warpAffine(img, vp, m, vp.size(), cv::INTER_NEAREST, cv::BORDER_TRANSPARENT);
}

void Renderer::draw_laser(const GuiState& s, const ViewTransform& v, const Layers& layers, cv::Mat& vp) {
  PoseSource used = PoseSource::kSlam;
  if (!place_latest_scan(s, layers.align_odometry, &rays_, &used)) return;
  cv::Mat overlay = vp.clone();
  for (const WorldRay& r : rays_) {
    if (r.range <= 0.0f) continue;
    cv::line(overlay, to_cv(v, r.x0, r.y0), to_cv(v, r.x0 + r.dx * r.range, r.y0 + r.dy * r.range), color::kLaser, 1,
             cv::LINE_AA, kShift);
  }
  cv::addWeighted(overlay, style_.laser_alpha, vp, 1.0 - style_.laser_alpha, 0.0, vp);
  for (const WorldRay& r : rays_) {
    if (r.range <= 0.0f) continue;
    cv::circle(vp, to_cv(v, r.x0 + r.dx * r.range, r.y0 + r.dy * r.range), 2 << kShift, color::kLaser, cv::FILLED,
               cv::LINE_AA, kShift);
  }
}

void Renderer::draw(const GuiState& s, ViewTransform view, const Layers& layers, const Cursor& cursor,
                    cv::Mat* canvas) {
  if (canvas->empty() || canvas->type() != CV_8UC3) canvas->create(canvas_size_for_width(1000, style_), CV_8UC3);
  const CanvasLayout lay = canvas_layout(canvas->size(), style_);
  view.set_viewport(lay.viewport.width, lay.viewport.height);
  cv::Mat vp = (*canvas)(lay.viewport);

  draw_map(s, view, layers, vp);
  if (layers.laser) draw_laser(s, view, layers, vp);
  if (layers.particles) {
    for (const Particle& p : s.particles) {
      cv::circle(vp, to_cv(view, p.pose.x, p.pose.y), 2 << kShift, color::kParticle, cv::FILLED, cv::LINE_8, kShift);
    }
  }
  if (layers.path && s.path.size() >= 2) {
    std::vector<cv::Point> pts;
    for (const Pose2D& p : s.path) pts.push_back(to_cv(view, p.x, p.y));
    cv::polylines(vp, pts, false, color::kPath, 2, cv::LINE_AA, kShift);
    const cv::Point half(3 << kShift, 3 << kShift);
    for (const cv::Point& p : pts) cv::rectangle(vp, p - half, p + half, color::kPath, cv::FILLED, cv::LINE_8, kShift);
  }
  const Pose2D odo_frame = odometry_display_transform(s, layers.align_odometry);
  for (PoseSource src : {PoseSource::kOdometry, PoseSource::kTrue, PoseSource::kSlam}) {
    if (!trace_visible(layers, src)) continue;
    const PoseTrack& t = s.poses[static_cast<int>(src)];
    const Pose2D frame = src == PoseSource::kOdometry ? odo_frame : Pose2D{};
    // TRUE_POSE is drawn wider, under SLAM_POSE, so that a good estimate leaves a red rim around the blue.
    draw_trace(vp, view, t.trace, frame, pose_source_color(src), src == PoseSource::kTrue ? 5 : 2);
    if (const auto p = display_pose(s, src, layers.align_odometry)) {
      draw_pose_arrow(vp, view, *p, style_.robot_size_m, pose_source_color(src));
    }
  }
  if (layers.frontiers && s.exploration.has_target) {
    draw_marker_cross(vp, view, s.exploration.target_x, s.exploration.target_y, color::kTarget, 8);
  }
  if (s.last_goal) draw_marker_cross(vp, view, s.last_goal->x, s.last_goal->y, color::kGoal, 6);
  draw_scale_bar(vp, view, style_.font_scale);
  if (s.messages == 0 && !s.map) {
    const std::string wait = "Waiting for messages...  (h: help)";
    put_text(vp, wait, {(vp.cols - text_width(wait, style_.font_scale * 1.3)) / 2, vp.rows / 2},
             style_.font_scale * 1.3, cv::Scalar(235, 235, 235));
  }
  if (layers.help) draw_help(vp);

  if (lay.panel.width > 0) {
    cv::Mat panel = (*canvas)(lay.panel);
    draw_panel(s, layers, panel);
  }
  if (lay.status.height > 0) {
    cv::Mat bar = (*canvas)(lay.status);
    draw_status(s, view, layers, cursor, bar);
  }
}

void Renderer::draw_panel(const GuiState& s, const Layers& layers, cv::Mat& panel) const {
  panel.setTo(color::kPanel);
  cv::line(panel, {0, 0}, {0, panel.rows}, cv::Scalar(180, 180, 180), 1);
  const double fs = style_.font_scale;
  const int lh = static_cast<int>(std::lround(40 * fs)) + 2;  // line height
  int y = lh;
  auto heading = [&](const std::string& t) {
    put_text(panel, t, {10, y}, fs * 1.05, color::kText, 1);
    y += lh;
  };
  auto checkbox = [&](bool on, const std::string& label, const cv::Scalar& c) {
    const cv::Rect box(12, y - lh + 5, lh - 6, lh - 6);
    cv::rectangle(panel, box, cv::Scalar(90, 90, 90), 1);
    if (on) cv::rectangle(panel, box + cv::Point(3, 3) - cv::Size(6, 6), cv::Scalar(60, 110, 230), cv::FILLED);
    put_text(panel, label, {box.x + box.width + 8, y}, fs, c);
    y += lh;
  };
  const double t = s.messages > 0 ? utime_to_seconds(s.last_event_utime - s.first_event_utime) : 0.0;
  put_text(panel, fmt("t = %.1f s", t, 0), {panel.cols - 95, lh}, fs, cv::Scalar(90, 90, 90));
  heading("Data to show:");
  for (const auto& tg : layer_toggles()) {
    if (tg.flag == &Layers::trace_true || tg.flag == &Layers::trace_odometry || tg.flag == &Layers::trace_slam ||
        tg.flag == &Layers::align_odometry) {
      continue;
    }
    checkbox(layers.*(tg.flag), std::string("[") + tg.key + "] " + tg.label, color::kText);
  }
  y += lh / 2;
  heading("Pose traces:");
  const char trace_keys[kNumPoseSources] = {'1', '2', '3'};
  const bool trace_on[kNumPoseSources] = {layers.trace_true, layers.trace_odometry, layers.trace_slam};
  for (int i = 0; i < kNumPoseSources; ++i) {
    const auto src = static_cast<PoseSource>(i);
    checkbox(trace_on[i], std::string("[") + trace_keys[i] + "] " + pose_source_name(src), pose_source_color(src));
  }
  checkbox(layers.align_odometry, "[o] Align odometry", color::kText);
  put_text(panel, "[c] Clear traces", {14, y}, fs, color::kText);
  y += lh + lh / 2;

  heading("Exploration state:");
  for (int st = 0; st < kNumExplorationStates; ++st) {
    const bool current = s.exploration.valid && s.exploration.state == st;
    const cv::Rect bar(10, y - lh + 5, panel.cols - 20, lh - 4);
    cv::Scalar fill(205, 205, 205);
    if (current) {
      fill = s.exploration.status == exploration_status_t::STATUS_FAILED     ? cv::Scalar(110, 110, 240)
             : s.exploration.status == exploration_status_t::STATUS_COMPLETE ? cv::Scalar(120, 220, 120)
                                                                              : cv::Scalar(110, 220, 250);
    }
    cv::rectangle(panel, bar, fill, cv::FILLED);
    const std::string name = exploration_state_name(st);
    put_text(panel, name, {bar.x + (bar.width - text_width(name, fs)) / 2, y - 3}, fs, color::kText);
    y += lh;
  }
  if (s.exploration.valid) {
    put_text(panel, std::string("Status: ") + exploration_status_name(s.exploration.status), {12, y}, fs, color::kText);
    y += lh;
  }
  if (s.exploration.has_target) {
    put_text(panel, fmt("Target: (%.2f, %.2f)", s.exploration.target_x, s.exploration.target_y), {12, y}, fs,
             color::kTarget);
    y += lh;
  }
  y += lh / 2;
  std::string counts = std::to_string(s.particles.size()) + " particles, path ";
  counts += s.path_not_found ? "not found" : std::to_string(s.path.size());
  put_text(panel, counts, {12, y}, fs, color::kText);
  y += lh;
  if (s.last_goal) {
    put_text(panel, fmt("Goal: (%.2f, %.2f)", s.last_goal->x, s.last_goal->y), {12, y}, fs, color::kGoal);
    y += lh;
  }
  if (!s.last_error.empty()) {
    put_text(panel, s.last_error.substr(0, 34), {12, y}, fs * 0.9, cv::Scalar(0, 0, 200));
    y += lh;
  }
  if (y + lh < panel.rows) put_text(panel, "[h] help", {12, panel.rows - 10}, fs, cv::Scalar(90, 90, 90));
}

void Renderer::draw_status(const GuiState& s, const ViewTransform& v, const Layers& layers, const Cursor& c,
                           cv::Mat& bar) const {
  bar.setTo(color::kPanel);
  cv::line(bar, {0, 0}, {bar.cols, 0}, cv::Scalar(180, 180, 180), 1);
  const double fs = style_.font_scale;
  const int line1 = bar.rows / 2 - 3, line2 = bar.rows - 6;
  std::string l1 = "Global: -";
  if (s.map) {
    const GridGeometry& g = s.map->geometry();
    l1 = fmt("Map: %.0f x %.0f cells", g.width, g.height) + fmt(" of %.3f m, origin (%.2f", g.meters_per_cell, g.origin_x) +
         fmt(", %.2f)", g.origin_y, 0);
  }
  if (c.inside) {
    const double wx = v.pixel_to_world_x(c.x), wy = v.pixel_to_world_y(c.y);
    l1 = fmt("Global: (%.2f, %.2f)", wx, wy);
    if (s.map) {
      const CellIndex cell = s.map->geometry().world_to_cell(wx, wy);
      l1 += fmt("  Cell: (%.0f, %.0f)", cell.x, cell.y);
      l1 += s.map->contains(cell.x, cell.y) ? fmt("  Log-odds: %.0f", (*s.map)(cell.x, cell.y), 0)
                                            : std::string("  (outside the map)");
    }
  }
  put_text(bar, l1, {8, line1}, fs, color::kText);
  int x = 8;
  for (PoseSource src : {PoseSource::kTrue, PoseSource::kOdometry, PoseSource::kSlam}) {
    const auto p = display_pose(s, src, layers.align_odometry);
    if (!p) continue;
    const std::string t = std::string(pose_source_name(src)) + ": " + fmt_pose(*p);
    put_text(bar, t, {x, line2}, fs, pose_source_color(src));
    x += text_width(t, fs) + 18;
  }
}

void Renderer::draw_help(cv::Mat& vp) const {
  const std::vector<std::string> lines = help_lines();
  const double fs = style_.font_scale * 1.05;
  const int lh = static_cast<int>(std::lround(40 * fs));
  int w = 0;
  for (const auto& l : lines) w = std::max(w, text_width(l, fs));
  const cv::Rect box = cv::Rect((vp.cols - w) / 2 - 16, (vp.rows - lh * static_cast<int>(lines.size())) / 2 - 16,
                                w + 32, lh * static_cast<int>(lines.size()) + 24) &
                       cv::Rect(0, 0, vp.cols, vp.rows);
  cv::Mat roi = vp(box);
  cv::Mat dark(roi.size(), roi.type(), cv::Scalar(30, 30, 30));
  cv::addWeighted(dark, 0.82, roi, 0.18, 0.0, roi);
  int y = box.y + 16 + lh - 6;
  for (const auto& l : lines) {
    put_text(vp, l, {box.x + 16, y}, fs, cv::Scalar(245, 245, 245));
    y += lh;
  }
}

}  // namespace botlab::gui
