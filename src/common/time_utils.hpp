#pragma once
// Time in the project is int64 microseconds (utime). Only executables read the clock.
#include <chrono>
#include <cstdint>

namespace botlab {

inline int64_t seconds_to_utime(double s) { return static_cast<int64_t>(s * 1e6 + (s >= 0 ? 0.5 : -0.5)); }
inline double utime_to_seconds(int64_t us) { return static_cast<double>(us) * 1e-6; }

// Wall-clock time in microseconds since the epoch (for adapters; algorithms take time as input).
inline int64_t utime_now() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch()).count();
}

// Monotonic seconds, for measuring processing time.
inline double monotonic_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace botlab
