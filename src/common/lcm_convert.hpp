#pragma once
// Conversions between LCM messages and the plain values the algorithms take (the scan's entry check:
// common/scan_import.hpp).
#include <string>
#include <vector>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/laser_scan.hpp"
#include "common/pose.hpp"
#include "common/scan_import.hpp"

namespace botlab {

// A lidar_t as a plain scan message (checked later, common/scan_import.hpp).
ScanMessage scan_message_from_msg(const lidar_t& msg);
// scan_from_message on a lidar_t.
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
