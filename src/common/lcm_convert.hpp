#pragma once
// Conversions between LCM messages and the plain values the algorithms take. Input checks live here.
#include <string>
#include <vector>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/laser_scan.hpp"
#include "common/pose.hpp"

namespace botlab {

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
  // stamp the END (-1; detect_scan_stamp below tells from the log, slam_main --scan-start-offset auto).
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

// Checks and normalises a lidar_t. Returns false and sets *error when the message is unusable
// (num_ranges <= 0 or not matching the arrays). Bad beams become no-returns; times that do not span a
// revolution (real drivers stamp a whole scan at once) or run backwards are spread over the period;
// times on another clock than utime are moved onto utime's (see max_clock_offset_s).
bool scan_from_msg(const lidar_t& msg, const ScanImportParams& params, LaserScan* out, std::string* error);

lidar_t scan_to_msg(const LaserScan& scan);

// Which end of its revolution a scan's utime marks, from when the scans reached the recorder (the log's
// event times, or receive times live): a driver cannot publish a revolution before its last beam, so
// scans stamped at the START arrive at least one period later (relative to their utime) than the
// odometry does over the same link; scans that arrive as early as the odometry are stamped at the END
// (as in the real botlab drive-square log: far less than a period apart at best). Comparing the two
// minimum latencies cancels the clocks' offset. Undecided when the odometry's latencies are all under
// 1 ms (a log written with event time = utime: a simulator or an import) or too few messages.
struct ScanStampCheck {
  bool decided = false;
  double start_offset_s = 0.0;  // for ScanImportParams::start_offset_s: -1 = utime is the end, 0 = start
  double scan_min_latency_s = 0.0, odometry_min_latency_s = 0.0;
};
ScanStampCheck detect_scan_stamp(const std::vector<int64_t>& scan_latency_us,
                                 const std::vector<int64_t>& odometry_latency_us, double scan_period_s);

inline TimedPose timed_pose_from_msg(const pose_xyt_t& m) { return {m.utime, {m.x, m.y, wrap_angle(m.theta)}}; }
inline TimedPose timed_pose_from_msg(const odometry_t& m) { return {m.utime, {m.x, m.y, wrap_angle(m.theta)}}; }
pose_xyt_t pose_to_msg(const TimedPose& p);
odometry_t odometry_to_msg(const TimedPose& p);

}  // namespace botlab
