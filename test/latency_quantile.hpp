#pragma once
// The latency benchmarks' quantile: the sample nearest to rank q (N - 1), NaN for no samples.
#include <algorithm>
#include <cmath>
#include <vector>

inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}
