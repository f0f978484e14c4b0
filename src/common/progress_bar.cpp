#include "common/progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "common/time_utils.hpp"

namespace botlab {

ProgressBar::ProgressBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}

void ProgressBar::update(double fraction, int64_t count, const char* unit) {
  if (!enabled_) return;
  const int pct = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
  if (pct == last_pct_) return;
  last_pct_ = pct;
  constexpr int kWidth = 40;
  const int fill = pct * kWidth / 100;
  std::fprintf(stderr, "\r[%.*s%*s] %3d%%  %lld %s", fill, "========================================",
               kWidth - fill, "", pct, static_cast<long long>(count), unit);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::status(const std::string& text, double min_interval_s) {
  if (!enabled_) return;
  const double now = monotonic_seconds();
  if (now - last_status_s_ < min_interval_s) return;
  last_status_s_ = now;
  // Blanks over the rest of a longer previous line.
  const int pad = static_cast<int>(last_width_ > text.size() ? last_width_ - text.size() : 0);
  std::fprintf(stderr, "\r%s%*s", text.c_str(), pad, "");
  std::fflush(stderr);
  last_width_ = text.size();
  drawn_ = true;
}

void ProgressBar::done() {
  if (enabled_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace botlab
