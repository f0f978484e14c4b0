// libFuzzer target: lidar_t from arbitrary bytes, then the entry check scan_from_msg. An accepted scan
// must keep LaserScan's promises: finite ranges (0 or within the limits), finite angles, ordered times.
#include <cmath>
#include <string>

#include "common/lcm_convert.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lidar_t msg;
  if (!botlab::fuzz::decode(data, size, &msg)) return 0;
  const botlab::ScanImportParams params;
  botlab::LaserScan scan;
  std::string error;
  if (!botlab::scan_from_msg(msg, params, &scan, &error)) {
    FUZZ_CHECK(!error.empty());
    return 0;
  }
  FUZZ_CHECK(scan.size() == static_cast<size_t>(msg.num_ranges));
  FUZZ_CHECK(scan.thetas.size() == scan.size() && scan.times.size() == scan.size());
  for (size_t i = 0; i < scan.size(); ++i) {
    const float r = scan.ranges[i];
    FUZZ_CHECK(std::isfinite(r) && std::isfinite(scan.thetas[i]));
    FUZZ_CHECK(r == 0.0f || (r >= params.min_range_m && r <= params.max_range_m));
    if (i > 0) FUZZ_CHECK(scan.times[i] >= scan.times[i - 1]);
  }
  // The beams' times lie within a few scan periods of utime, whatever clock the message used.
  const double lead_us = static_cast<double>(scan.start_utime()) - static_cast<double>(scan.utime);
  const double span_us = static_cast<double>(scan.end_utime()) - static_cast<double>(scan.start_utime());
  FUZZ_CHECK(std::fabs(lead_us) <= 1e6 * params.max_clock_offset_s + 1.0);
  FUZZ_CHECK(span_us <= 4e6 * params.scan_period_s + 1.0);
  return 0;
}
