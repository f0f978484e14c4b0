#include "botgui/input.hpp"

#include <cctype>
#include <cmath>

namespace botlab::gui {

int normalize_key(int key) {
  constexpr int kQtLeft = 0x01000012, kQtUp = 0x01000013, kQtRight = 0x01000014, kQtDown = 0x01000015;
  switch (key) {
    case kQtLeft: return kKeyLeft;
    case kQtUp: return kKeyUp;
    case kQtRight: return kKeyRight;
    case kQtDown: return kKeyDown;
    default: return key;
  }
}

InputResult ViewerInput::on_key(int key, Layers* layers, ViewTransform* view) {
  InputResult r;
  key = normalize_key(key);
  if (key < 0) return r;
  const int k = (key < 128) ? std::tolower(key) : key;
  for (const auto& t : layer_toggles()) {
    if (k == t.key) {
      layers->*(t.flag) = !(layers->*(t.flag));
      return r;
    }
  }
  const double cx = 0.5 * view->width(), cy = 0.5 * view->height();
  switch (k) {
    case 'q': case kKeyEscape: r.quit = true; break;
    case 'c': r.clear_traces = true; break;
    case 'h': layers->help = !layers->help; break;
    case 's': r.save_screenshot = true; break;
    case 'r': auto_fit_ = true; break;
    case '+': case '=': view->zoom_at(cx, cy, params_.key_zoom); auto_fit_ = false; break;
    case '-': case '_': view->zoom_at(cx, cy, 1.0 / params_.key_zoom); auto_fit_ = false; break;
    case kKeyLeft: view->pan_pixels(params_.key_pan_px, 0); auto_fit_ = false; break;
    case kKeyRight: view->pan_pixels(-params_.key_pan_px, 0); auto_fit_ = false; break;
    case kKeyUp: view->pan_pixels(0, params_.key_pan_px); auto_fit_ = false; break;
    case kKeyDown: view->pan_pixels(0, -params_.key_pan_px); auto_fit_ = false; break;
    default: break;
  }
  return r;
}

void ViewerInput::track_cursor(double x, double y, const ViewTransform& view) {
  cursor_.x = x;
  cursor_.y = y;
  cursor_.inside = x >= 0 && y >= 0 && x < view.width() && y < view.height();
}

InputResult ViewerInput::on_mouse(MouseEvent ev, double x, double y, double wheel_notches, ViewTransform* view) {
  InputResult r;
  track_cursor(x, y, *view);
  switch (ev) {
    case MouseEvent::kLeftDown:
      dragging_ = cursor_.inside;
      drag_x_ = x;
      drag_y_ = y;
      break;
    case MouseEvent::kLeftUp: dragging_ = false; break;
    case MouseEvent::kMove:
      if (dragging_ && (x != drag_x_ || y != drag_y_)) {
        view->pan_pixels(x - drag_x_, y - drag_y_);
        drag_x_ = x;
        drag_y_ = y;
        auto_fit_ = false;
      }
      break;
    case MouseEvent::kRightDown:
      if (cursor_.inside) r.goal = Pose2D{view->pixel_to_world_x(x), view->pixel_to_world_y(y), 0.0};
      break;
    case MouseEvent::kWheel:
      if (params_.wheel_zooms && cursor_.inside && wheel_notches != 0.0) {
        view->zoom_at(x, y, std::pow(params_.wheel_zoom, wheel_notches));
        auto_fit_ = false;
      }
      break;
  }
  return r;
}

std::vector<std::string> help_lines() {
  std::vector<std::string> lines = {"Keys"};
  for (const auto& t : layer_toggles()) lines.push_back(std::string("  ") + t.key + "  toggle " + t.label);
  lines.insert(lines.end(), {"  c  clear the pose traces", "  r  fit the view to the map (and follow it)",
                             "  + -  zoom in / out", "  arrows  pan", "  s  save a screenshot (botgui-*.png)",
                             "  h  this help", "  q Esc  quit", "Mouse",
                             "  wheel  zoom at the cursor (Qt: zooms the picture)", "  left drag  pan",
                             "  right click  send a goal (MOTION_PLANNER_GOAL)"});
  return lines;
}

}  // namespace botlab::gui
