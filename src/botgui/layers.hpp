#pragma once
// Which layers the viewer draws, and THE table of layer toggles (key, name, label) that the keyboard
// handler, the side panel, the help overlay and the headless --show/--hide flags all read.
#include <string>
#include <vector>

namespace botlab::gui {

struct Layers {
  bool map = true;
  bool laser = true;
  bool particles = true;
  bool path = true;
  bool frontiers = true;
  bool distances = false;       // obstacle-distance overlay
  bool trace_true = true;       // TRUE_POSE trace (red)
  bool trace_odometry = true;   // ODOMETRY trace (orange)
  bool trace_slam = true;       // SLAM_POSE trace (blue)
  bool align_odometry = false;  // draw ODOMETRY aligned to the first TRUE_POSE instead of in its own frame
  bool help = false;            // the help overlay
};

struct LayerToggle {
  char key;             // the key that toggles it in the window
  const char* name;     // its name for --show / --hide
  const char* label;    // what the panel and help say
  bool Layers::*flag;
};

const std::vector<LayerToggle>& layer_toggles();

// Sets the named layer (a LayerToggle name). Returns false for an unknown name.
bool set_layer(Layers* layers, const std::string& name, bool on);
// "map, laser, ..." for flag help and error messages.
std::string layer_names();

}  // namespace botlab::gui
