#pragma once
// CARMEN log -> LCM log: LIDAR (botlab convention), TRUE_POSE and SLAM_POSE from the logged (corrected)
// laser poses, ODOMETRY from the logged odometry or synthesised with the odometry motion model.
#include <cstdint>
#include <climits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <lcmtypes/lidar_t.hpp>

#include "common/channels.hpp"
#include "common/lcm_log.hpp"
#include "tools/carmen_log.hpp"
#include "tools/odometry_noise.hpp"

namespace botlab {

enum class CarmenOdometrySource {
  kLaserLines,   // the odometry pose each FLASER / ROBOTLASER1 line carries, at the scan's time
  kOdomLines,    // the ODOM lines
  kNone,
};

struct CarmenImportOptions {
  ChannelNames channels;
  CarmenParseParams parse;
  // Beam times spread over this, starting at the line's timestamp. 0: the scan is stamped at once (CARMEN
  // logs carry no beam times), and readers decide what that means (slam_main: a partial turn is instantaneous).
  double sweep_time_s = 0.0;
  // FLASER ranges at or above this are no-returns (0); ROBOTLASER1 lines give their own maximum.
  double max_range_m = 80.0;
  CarmenOdometrySource odometry_source = CarmenOdometrySource::kLaserLines;
  // When set: ODOMETRY is synthesised from the laser poses (one per scan), ignoring odometry_source.
  std::optional<OdometryNoiseParams> synthetic_odometry;
  uint32_t seed = 1;
  bool write_true_pose = true;
  bool write_slam_pose = true;
  int max_warnings = 10;   // per kind of problem; the rest are only counted
  // Scans sharing one timestamp (logs printed with six significant digits) are kept in file order and
  // spread evenly between their stamp and the next distinct one; the last group of a log, with no next
  // stamp, takes the per-scan interval of the group before it, or this when there is none.
  double duplicate_stamp_period_s = 0.1;
};

struct CarmenImportStats {
  int64_t lines = 0;
  int64_t scans = 0;                 // LIDAR messages written
  int64_t scans_out_of_order = 0;    // laser lines skipped: timestamp before the previous scan's
  int64_t scans_restamped = 0;       // scans kept with the previous scan's timestamp: given spread times
  int64_t odometry = 0;              // ODOMETRY messages written
  int64_t odom_out_of_order = 0;     // ODOM lines skipped: timestamp not after the previous one's
  int64_t ignored = 0;               // known CARMEN lines not imported (PARAM, NEFF, comments...)
  int64_t unknown = 0;               // lines whose first word is no CARMEN message
  int64_t bad = 0;                   // short lines, non-numbers
  int min_beams = 0, max_beams = 0;
  int64_t first_utime = 0, last_utime = 0;   // of the scans
  std::vector<std::string> warnings; // "file:line: problem", at most max_warnings of each kind
};

// The lidar_t of a CARMEN laser line: thetas clockwise (theta_i = -(start + i * resolution)), ranges
// outside (0, max range) -> 0, times spread over the sweep starting at utime.
lidar_t carmen_laser_to_lidar(const CarmenLaser& laser, int64_t utime, double sweep_time_s, double max_range_m);
// CARMEN timestamps (seconds) as utime.
int64_t carmen_utime(double seconds);

class CarmenImporter {
 public:
  CarmenImporter(const CarmenImportOptions& options, LogWriter& out);
  // Writes what finish() has not (see there); errors are swallowed here: call finish() to see them.
  ~CarmenImporter();
  CarmenImporter(const CarmenImporter&) = delete;
  CarmenImporter& operator=(const CarmenImporter&) = delete;
  // Imports one line; `where` ("file:line") names it in warnings. Scans stamped like the one before are
  // held until the next distinct stamp (or finish()) tells the span to spread them over; the counts in
  // stats() include them at once.
  void add_line(const std::string& text, const std::string& where);
  // End of input: writes the scans still held (call before closing the log).
  void finish();
  const CarmenImportStats& stats() const { return stats_; }

 private:
  struct Held {         // a line accepted but not written yet (a scan of the open stamp group, or ODOM)
    bool scan = true;
    CarmenLaser laser;
    CarmenOdom odom;
    int64_t utime = 0;  // ODOM: its own stamp; scans: assigned when the group closes
  };
  void add_laser(const CarmenLaser& laser, const std::string& where);
  void add_odom(const CarmenOdom& odom, const std::string& where);
  // Closes the open group of scans sharing group_utime_: spreads them over [group_utime_, next_utime)
  // (next_utime < 0: the end of input) and writes everything held, in time order.
  void close_group(int64_t next_utime);
  void write_scan(const CarmenLaser& laser, int64_t utime);
  void write_odom(const CarmenOdom& odom, int64_t utime);
  void warn(const std::string& kind, const std::string& text);

  CarmenImportOptions opt_;
  LogWriter& out_;
  OdometrySynthesizer synth_;
  CarmenImportStats stats_;
  int64_t last_scan_utime_ = INT64_MIN, last_odom_utime_ = INT64_MIN;  // raw stamps
  std::vector<Held> held_;
  int group_scans_ = 0;               // scans in the open group (stamp last_scan_utime_)
  double last_interval_us_ = 0.0;     // per-scan interval of the last closed group
  int64_t written_scans_ = 0;
  std::map<std::string, int> warned_;
};

}  // namespace botlab
