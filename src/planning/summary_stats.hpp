#pragma once
// Summary statistics of a sample (timings): min, mean, median, max and the population standard deviation.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace botlab {

struct SummaryStats {
  std::size_t count = 0;
  double min = 0.0, mean = 0.0, median = 0.0, max = 0.0, stddev = 0.0;
};

inline SummaryStats summarize(std::vector<double> v) {
  SummaryStats s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  const std::size_t m = v.size() / 2;
  s.median = v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = std::sqrt(ss / v.size());
  return s;
}

}  // namespace botlab
