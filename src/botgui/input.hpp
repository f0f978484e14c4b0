#pragma once
// The viewer's keyboard and mouse handling as a plain state machine (no window calls), so it is tested
// without a display. The live window translates highgui events into these calls and acts on the result.
//
// Keys: the layer toggles of layers.hpp (m l p a d f 1 2 3 o), c clear traces, r fit the view to the map
// (and follow it again), + / - zoom, arrows pan, s save a screenshot, h help, q or Esc quit.
// Mouse: wheel zooms at the cursor (with highgui's Qt backend: Qt's own picture zoom), left drag pans,
// right click sends a goal at the cursor.
#include <optional>
#include <string>
#include <vector>

#include "botgui/layers.hpp"
#include "botgui/view_transform.hpp"
#include "common/pose.hpp"

namespace botlab::gui {

// Key codes beyond ASCII, as highgui's waitKeyEx reports them (X11 / GTK keysyms).
constexpr int kKeyEscape = 27;
constexpr int kKeyLeft = 0xff51, kKeyUp = 0xff52, kKeyRight = 0xff53, kKeyDown = 0xff54;
// highgui's Qt backend reports Qt key codes instead; this maps them (and leaves other keys as they are).
int normalize_key(int key);

enum class MouseEvent { kMove, kLeftDown, kLeftUp, kRightDown, kWheel };

struct Cursor {
  bool inside = false;  // over the map viewport
  double x = 0, y = 0;  // viewport pixels
};

struct InputParams {
  double wheel_zoom = 1.25;  // zoom factor per wheel notch
  double key_zoom = 1.25;    // zoom factor per + / - press
  double key_pan_px = 60;    // pan per arrow press
  // highgui's Qt backend zooms the window's picture on the wheel by itself (and cannot be told not to),
  // so with Qt the wheel is left to it; + and - still zoom the map view.
  bool wheel_zooms = true;
};

struct InputResult {
  bool quit = false;
  bool clear_traces = false;
  bool save_screenshot = false;
  std::optional<Pose2D> goal;  // a goal to publish (theta 0)
};

class ViewerInput {
 public:
  explicit ViewerInput(InputParams params = {}) : params_(params) {}

  InputResult on_key(int key, Layers* layers, ViewTransform* view);
  // wheel_notches: positive = away from the user (zoom in); used by kWheel only.
  InputResult on_mouse(MouseEvent ev, double x, double y, double wheel_notches, ViewTransform* view);

  // True until the user zooms or pans: the window then keeps the view fitted to the map.
  bool auto_fit() const { return auto_fit_; }
  const Cursor& cursor() const { return cursor_; }

 private:
  void track_cursor(double x, double y, const ViewTransform& view);
  InputParams params_;
  bool auto_fit_ = true;
  bool dragging_ = false;
  double drag_x_ = 0, drag_y_ = 0;
  Cursor cursor_;
};

// The help overlay's lines (keys and mouse), generated from the same tables the handler uses.
std::vector<std::string> help_lines();

}  // namespace botlab::gui
