#include "botgui/view_transform.hpp"

namespace botlab::gui {

ViewTransform::ViewTransform(int viewport_width, int viewport_height, double center_x, double center_y,
                             double pixels_per_meter, ViewLimits limits)
    : cx_(center_x), cy_(center_y), limits_(limits) {
  set_viewport(viewport_width, viewport_height);
  ppm_ = clamp_scale(pixels_per_meter);
}

void ViewTransform::zoom_at(double px, double py, double factor) {
  if (!(factor > 0.0)) return;
  const double wx = pixel_to_world_x(px), wy = pixel_to_world_y(py);
  ppm_ = clamp_scale(ppm_ * factor);
  // Move the centre so that (wx, wy) is again under (px, py).
  cx_ = wx - (px - 0.5 * width_) / ppm_;
  cy_ = wy + (py - 0.5 * height_) / ppm_;
}

void ViewTransform::pan_pixels(double dx, double dy) {
  cx_ -= dx / ppm_;
  cy_ += dy / ppm_;
}

void ViewTransform::fit(const WorldRect& r, double margin_fraction) {
  if (!r.valid()) return;
  cx_ = 0.5 * (r.min_x + r.max_x);
  cy_ = 0.5 * (r.min_y + r.max_y);
  const double usable = std::clamp(1.0 - 2.0 * margin_fraction, 0.1, 1.0);
  ppm_ = clamp_scale(usable * std::min(width_ / (r.max_x - r.min_x), height_ / (r.max_y - r.min_y)));
}

}  // namespace botlab::gui
