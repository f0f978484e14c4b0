#pragma once
// A lidar scan as a plain value, checked and normalised where it enters (see lcm_convert.hpp):
// every beam has a finite range (0 = no return), a clockwise angle (botlab: the beam points along
// pose.theta - theta in the world) and a time, and beam times increase over the scan period.
#include <cstdint>
#include <vector>

namespace botlab {

struct LaserScan {
  int64_t utime = 0;             // the message's utime
  std::vector<float> ranges;     // metres; 0 = no return (invalid, NaN, inf, too short or too long)
  std::vector<float> thetas;     // clockwise beam angles, radians
  std::vector<int64_t> times;    // time of each beam, non-decreasing
  std::size_t size() const { return ranges.size(); }
  int64_t start_utime() const { return times.empty() ? utime : times.front(); }
  int64_t end_utime() const { return times.empty() ? utime : times.back(); }
};

}  // namespace botlab
