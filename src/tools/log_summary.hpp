#pragma once
// What a log holds, per channel: counts, rates, sizes, time span, message type (by fingerprint), and,
// when asked, whether every message decodes as the type its channel should carry. Plain values: the
// caller feeds events (log_info reads them with LogReader::on_any).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace botlab {

// Beam statistics of a lidar channel (filled when the channel is checked as lidar_t).
struct LidarStats {
  int64_t scans = 0;
  int32_t min_beams = 0, max_beams = 0;
  double mean_beams = 0.0;
  double median_time_span_ms = 0.0;   // times[last] - times[first] of a scan, median over scans
  int64_t ascending = 0, descending = 0;  // scans whose thetas increase / decrease from first to last
  double zero_range_share = 0.0;      // share of beams with range 0 (no return)
};

struct ChannelSummary {
  std::string channel;
  int64_t count = 0;
  int64_t bytes = 0;                  // payload bytes
  int64_t first_utime = 0, last_utime = 0;   // log (event) timestamps
  int64_t fingerprint = 0;            // of the first message
  int64_t other_fingerprints = 0;     // messages whose fingerprint differs from the first's
  std::string type;                   // type name(s) of the fingerprint, "" when unknown
  // Filled when the channel was checked against an expected type:
  std::string expected_type;
  int64_t decoded = 0;                // messages that decode cleanly as expected_type
  int64_t mismatched = 0;             // messages of another fingerprint
  int64_t undecodable = 0;            // right fingerprint, body does not decode
  LidarStats lidar;
  // Messages per second over the channel's time span (0 with fewer than two messages).
  double rate_hz() const;
};

struct LogSummary {
  std::string path;
  int64_t file_bytes = 0;
  int64_t events = 0;
  int64_t first_utime = 0, last_utime = 0;
  bool truncated = false;
  std::string truncation;             // the reader's message when truncated
  int64_t skipped_bytes = 0;          // corrupt bytes the reader skipped to find the next event
  std::vector<std::string> warnings;  // the reader's other warnings
  std::vector<ChannelSummary> channels;   // sorted by name
  double duration_s() const { return events > 1 ? (last_utime - first_utime) * 1e-6 : 0.0; }
  const ChannelSummary* find(const std::string& channel) const;
  // Number of messages that did not check (mismatched + undecodable over all checked channels).
  int64_t check_failures() const;
};

class LogSummarizer {
 public:
  // expected: channel -> type name (see message_types.hpp); those channels are decoded and checked.
  explicit LogSummarizer(std::map<std::string, std::string> expected = {});
  void add(const std::string& channel, const void* data, int len, int64_t log_utime);
  LogSummary summary() const;

 private:
  struct LidarAccum {
    int64_t scans = 0, beams = 0, zeros = 0, ascending = 0, descending = 0;
    int32_t min_beams = 0, max_beams = 0;
    std::vector<double> spans_ms;
  };
  void add_lidar(const void* data, int len, LidarAccum* acc);

  std::map<std::string, std::string> expected_;
  std::map<std::string, ChannelSummary> channels_;
  std::map<std::string, LidarAccum> lidar_;
  int64_t events_ = 0, first_ = 0, last_ = 0;
};

// Human-readable report (the log_info output) and a JSON form of the same numbers.
std::string format_summary(const LogSummary& s);
std::string summary_json(const LogSummary& s);

}  // namespace botlab
