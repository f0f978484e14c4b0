#pragma once
// A one-line progress display on stderr for programs that run for a while (slam_main on a log, explore_bench,
// botgui --video). It draws only when asked to and stderr is a terminal, so logs and pipes stay clean.
#include <cstdint>
#include <string>

namespace botlab {

class ProgressBar {
 public:
  // Draws nothing unless `enabled` and stderr is a terminal.
  explicit ProgressBar(bool enabled);
  // A bar of `fraction` (clamped to [0, 1]) then "COUNT UNIT", redrawn when the percentage changes.
  void update(double fraction, int64_t count, const char* unit);
  // A status line for work without a known end, redrawn at most every `min_interval_s` seconds of wall time.
  void status(const std::string& text, double min_interval_s = 1.0);
  // Ends the line (if anything was drawn).
  void done();
  bool enabled() const { return enabled_; }

 private:
  bool enabled_;
  bool drawn_ = false;
  int last_pct_ = -1;
  double last_status_s_ = -1e300;
  std::size_t last_width_ = 0;
};

}  // namespace botlab
