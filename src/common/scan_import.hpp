#pragma once
// A lidar scan as it arrives (the fields of a lidar_t, as plain values) and its entry check, which makes
// the LaserScan the algorithms take. The LCM side copies a lidar_t into a ScanMessage
// (common/lcm_convert.hpp); SlamSystem checks each one with the scan period it measured.
#include <cstdint>
#include <string>
#include <vector>

#include "common/laser_scan.hpp"

namespace botlab {

// One revolution as the driver sent it: nothing checked yet (num_ranges may disagree with the arrays).
struct ScanMessage {
  int64_t utime = 0;
  int32_t num_ranges = 0;
  std::vector<float> ranges;
  std::vector<float> thetas;
  std::vector<int64_t> times;
  std::vector<float> intensities;
};

struct ScanImportParams {
  double min_range_m = 0.15;        // shorter ranges are inside the robot: no return
  // Longer ranges: no return. Beyond every indoor lidar's reach (RPLIDAR 12-18 m, Hokuyo 30 m), short of the
  // 80 m a SICK reports for "nothing seen".
  double max_range_m = 50.0;
  double scan_period_s = 0.2;       // one revolution; used when the message's times do not span the scan
  double min_time_span_s = 0.005;   // times spanning less than this (a scan stamped at once; real botlab
                                    // drivers: 0.2-3.5 ms) are respread; a SICK sweep (13 ms) is kept
  // Where the revolution starts relative to utime when times are respread: the beams get times
  // utime + start_offset_s * period ... utime + (start_offset_s + 1) * period. The real botlab logs
  // stamp the END (-1; common/lcm_convert.hpp's detect_scan_stamp tells from the log, slam_main --scan-start-offset auto).
  double start_offset_s = 0.0;
  // Beam times further than this from utime come from another clock (a sensor's own clock): they keep
  // their spacing but are moved so the first beam is at utime + start_offset_s * period.
  double max_clock_offset_s = 1.0;
  // A scan stamped at once whose beams cover less than this angle (summed over consecutive beams) comes
  // from a mirror scanner (SICK, Hokuyo: 180-270 degrees), whose sweep is a small part of the interval
  // between the scans it sends: its beams all get utime, as GMapping and Cartographer assume for scans
  // without beam times. A full turn (RPLIDAR, the simulator) is a revolution spread over the period.
  double min_revolution_span_rad = 5.236;  // 300 degrees
};

// Checks and normalises a scan message. Returns false and sets *error when the message is unusable
// (num_ranges <= 0 or not matching the arrays). Bad beams become no-returns; times that do not span a
// revolution (real drivers stamp a whole scan at once) or run backwards are spread over the period;
// times on another clock than utime are moved onto utime's (see max_clock_offset_s).
bool scan_from_message(const ScanMessage& msg, const ScanImportParams& params, LaserScan* out, std::string* error);

}  // namespace botlab
