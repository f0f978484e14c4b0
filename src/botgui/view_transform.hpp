#pragma once
// THE viewer's world <-> pixel transform (zoom, pan, fit). Pixel coordinates are continuous, with pixel
// (i, j) covering [i, i+1) x [j, j+1) of the viewport; the viewport's y axis points down, the world's up.
#include <algorithm>

namespace botlab::gui {

struct WorldRect {
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  bool valid() const { return max_x > min_x && max_y > min_y; }
};

struct ViewLimits {
  double min_pixels_per_meter = 2.0;     // zoomed out: 2 px per metre (a 400 m field in a 800 px view)
  double max_pixels_per_meter = 2000.0;  // zoomed in: a 5 cm cell is 100 px
};

class ViewTransform {
 public:
  ViewTransform() = default;
  ViewTransform(int viewport_width, int viewport_height, double center_x, double center_y,
                double pixels_per_meter, ViewLimits limits = {});

  int width() const { return width_; }
  int height() const { return height_; }
  double center_x() const { return cx_; }
  double center_y() const { return cy_; }
  double pixels_per_meter() const { return ppm_; }

  double world_to_pixel_x(double wx) const { return (wx - cx_) * ppm_ + 0.5 * width_; }
  double world_to_pixel_y(double wy) const { return 0.5 * height_ - (wy - cy_) * ppm_; }
  double pixel_to_world_x(double px) const { return cx_ + (px - 0.5 * width_) / ppm_; }
  double pixel_to_world_y(double py) const { return cy_ - (py - 0.5 * height_) / ppm_; }

  void set_viewport(int width, int height) { width_ = std::max(1, width); height_ = std::max(1, height); }
  // Multiplies the scale by factor, keeping the world point under pixel (px, py) fixed.
  void zoom_at(double px, double py, double factor);
  // Moves the view so the world follows the cursor by (dx, dy) pixels (a drag).
  void pan_pixels(double dx, double dy);
  // Centres the rectangle and scales it to fill the viewport, leaving margin_fraction of it free.
  void fit(const WorldRect& rect, double margin_fraction = 0.05);

 private:
  double clamp_scale(double ppm) const {
    return std::clamp(ppm, limits_.min_pixels_per_meter, limits_.max_pixels_per_meter);
  }
  int width_ = 800, height_ = 600;
  double cx_ = 0, cy_ = 0, ppm_ = 60.0;
  ViewLimits limits_;
};

}  // namespace botlab::gui
