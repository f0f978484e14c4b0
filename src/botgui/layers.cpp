#include "botgui/layers.hpp"

namespace botlab::gui {

const std::vector<LayerToggle>& layer_toggles() {
  static const std::vector<LayerToggle> toggles = {
      {'m', "map", "Map", &Layers::map},
      {'l', "laser", "Laser", &Layers::laser},
      {'p', "particles", "Particles", &Layers::particles},
      {'a', "path", "Path", &Layers::path},
      {'d', "distances", "Obstacle distances", &Layers::distances},
      {'f', "frontiers", "Frontiers", &Layers::frontiers},
      {'1', "true", "TRUE_POSE trace", &Layers::trace_true},
      {'2', "odometry", "ODOMETRY trace", &Layers::trace_odometry},
      {'3', "slam", "SLAM_POSE trace", &Layers::trace_slam},
      {'o', "align-odometry", "Align odometry", &Layers::align_odometry},
  };
  return toggles;
}

bool set_layer(Layers* layers, const std::string& name, bool on) {
  if (name == "help") {  // the help overlay (key h), not a data layer
    layers->help = on;
    return true;
  }
  for (const auto& t : layer_toggles()) {
    if (name == t.name) {
      layers->*(t.flag) = on;
      return true;
    }
  }
  return false;
}

std::string layer_names() {
  std::string s;
  for (const auto& t : layer_toggles()) s += (s.empty() ? "" : ", ") + std::string(t.name);
  return s + ", help";
}

}  // namespace botlab::gui
