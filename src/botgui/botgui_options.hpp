#pragma once
// The botgui executable's options (flags in botgui_main.cpp).
#include <optional>
#include <string>
#include <vector>

#include "botgui/layers.hpp"
#include "common/channels.hpp"

namespace botlab::gui {

struct BotguiOptions {
  // Live
  std::string lcm_url;             // empty: $LCM_DEFAULT_URL, else the default
  double redraw_hz = 20.0;
  // Headless
  std::vector<std::string> logs;   // --log (several merge by time)
  std::string png;                 // --png OUT.png
  std::string video;               // --video OUT.mp4
  std::optional<double> at_s;      // --at SECONDS from the first event
  double fps = 10.0;               // --fps (log seconds -> frames)
  std::string fit = "content";     // --fit content|map: what the headless view frames
  // Both
  int width = 1000;                // canvas width; the map view is square (height = width - panel + status)
  ChannelNames channels;
  Layers layers;
  bool quiet = false;
};

// Headless rendering: returns the process exit code.
int run_headless(const BotguiOptions& opt);
// The live window: returns the process exit code.
int run_live(const BotguiOptions& opt);

}  // namespace botlab::gui
