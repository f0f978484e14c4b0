#include "tools/log_summary.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdarg>
#include <cstdio>
#include <ctime>

#include <nlohmann/json.hpp>

#include <lcmtypes/lidar_t.hpp>

#include "common/lcm_decode.hpp"
#include "tools/message_types.hpp"

namespace botlab {

double ChannelSummary::rate_hz() const {
  if (count < 2 || last_utime <= first_utime) return 0.0;
  return static_cast<double>(count - 1) / ((last_utime - first_utime) * 1e-6);
}

const ChannelSummary* LogSummary::find(const std::string& channel) const {
  for (const auto& c : channels)
    if (c.channel == channel) return &c;
  return nullptr;
}

int64_t LogSummary::check_failures() const {
  int64_t n = 0;
  for (const auto& c : channels) n += c.mismatched + c.undecodable;
  return n;
}

LogSummarizer::LogSummarizer(std::map<std::string, std::string> expected) : expected_(std::move(expected)) {}

void LogSummarizer::add(const std::string& channel, const void* data, int len, int64_t ts) {
  if (events_ == 0) first_ = ts;
  last_ = ts;
  ++events_;
  ChannelSummary& c = channels_[channel];
  const int64_t fp = message_fingerprint(data, len);
  if (c.count == 0) {
    c.channel = channel;
    c.first_utime = ts;
    c.fingerprint = fp;
    c.type = message_type_names(fp);
    // lcm-logger's own probe: a text message, not an LCM type.
    if (c.type.empty() && channel == "LCM_SELF_TEST") c.type = "(lcm self test)";
  } else if (fp != c.fingerprint) {
    ++c.other_fingerprints;
  }
  ++c.count;
  c.bytes += len;
  c.last_utime = ts;

  const auto e = expected_.find(channel);
  if (e == expected_.end()) return;
  const MessageTypeInfo* t = message_type_by_name(e->second);
  if (t == nullptr) return;
  c.expected_type = t->name;
  if (fp != t->fingerprint) {
    ++c.mismatched;
  } else if (!t->decodes(data, len)) {
    ++c.undecodable;
  } else {
    ++c.decoded;
    if (t->name == lidar_t::getTypeName()) add_lidar(data, len, &lidar_[channel]);
  }
}

void LogSummarizer::add_lidar(const void* data, int len, LidarAccum* a) {
  lidar_t m;
  if (!decode_message(data, len, &m)) return;
  const int n = m.num_ranges;
  a->min_beams = a->scans == 0 ? n : std::min(a->min_beams, n);
  a->max_beams = a->scans == 0 ? n : std::max(a->max_beams, n);
  ++a->scans;
  a->beams += n;
  for (float r : m.ranges) a->zeros += (r == 0.0f);
  if (n >= 2) {
    a->spans_ms.push_back((m.times[n - 1] - m.times[0]) * 1e-3);
    if (m.thetas[n - 1] > m.thetas[0]) ++a->ascending;
    if (m.thetas[n - 1] < m.thetas[0]) ++a->descending;
  }
}

LogSummary LogSummarizer::summary() const {
  LogSummary s;
  s.events = events_;
  s.first_utime = first_;
  s.last_utime = last_;
  for (const auto& [name, c] : channels_) {
    ChannelSummary out = c;
    const auto l = lidar_.find(name);
    if (l != lidar_.end() && l->second.scans > 0) {
      const LidarAccum& a = l->second;
      out.lidar.scans = a.scans;
      out.lidar.min_beams = a.min_beams;
      out.lidar.max_beams = a.max_beams;
      out.lidar.mean_beams = static_cast<double>(a.beams) / a.scans;
      out.lidar.ascending = a.ascending;
      out.lidar.descending = a.descending;
      out.lidar.zero_range_share = a.beams > 0 ? static_cast<double>(a.zeros) / a.beams : 0.0;
      std::vector<double> spans = a.spans_ms;
      if (!spans.empty()) {
        std::nth_element(spans.begin(), spans.begin() + spans.size() / 2, spans.end());
        out.lidar.median_time_span_ms = spans[spans.size() / 2];
      }
    }
    s.channels.push_back(std::move(out));
  }
  return s;
}

namespace {

// "2019-10-03 18:20:11 UTC" for timestamps that look like wall-clock time, else "".
std::string utc_date(int64_t utime) {
  if (utime < 946684800LL * 1000000LL) return "";  // before 2000: simulated or relative time
  const std::time_t t = static_cast<std::time_t>(utime / 1000000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

}  // namespace

std::string format_summary(const LogSummary& s) {
  std::string o;
  o += fmt("log:      %s (%" PRId64 " bytes)\n", s.path.c_str(), s.file_bytes);
  o += fmt("events:   %" PRId64 " on %zu channels\n", s.events, s.channels.size());
  o += fmt("duration: %.3f s\n", s.duration_s());
  const std::string d0 = utc_date(s.first_utime), d1 = utc_date(s.last_utime);
  o += fmt("first:    %" PRId64 " us%s%s\n", s.first_utime, d0.empty() ? "" : "  ", d0.c_str());
  o += fmt("last:     %" PRId64 " us%s%s\n", s.last_utime, d1.empty() ? "" : "  ", d1.c_str());
  if (s.truncated) o += "TRUNCATED: " + s.truncation + "\n";
  if (s.skipped_bytes > 0) o += fmt("CORRUPT: %" PRId64 " bytes skipped between events\n", s.skipped_bytes);
  for (const auto& w : s.warnings) o += "warning: " + w + "\n";
  o += fmt("\n%-22s %-22s %8s %9s %10s %10s %10s\n", "channel", "type", "count", "rate_Hz", "first_s",
           "last_s", "bytes");
  for (const auto& c : s.channels) {
    std::string type = c.type.empty() ? fmt("? (0x%016" PRIx64 ")", static_cast<uint64_t>(c.fingerprint)) : c.type;
    if (c.other_fingerprints > 0) type += fmt(" +%" PRId64 " other", c.other_fingerprints);
    o += fmt("%-22s %-22s %8" PRId64 " %9.2f %10.3f %10.3f %10" PRId64 "\n", c.channel.c_str(), type.c_str(),
             c.count, c.rate_hz(), (c.first_utime - s.first_utime) * 1e-6, (c.last_utime - s.first_utime) * 1e-6,
             c.bytes);
  }
  bool header = false;
  for (const auto& c : s.channels) {
    if (c.expected_type.empty()) continue;
    if (!header) o += "\ncheck (decoding each channel as the type its name calls for):\n";
    header = true;
    const bool ok = c.mismatched == 0 && c.undecodable == 0;
    o += fmt("  %-22s as %-22s %s: %" PRId64 " decoded", c.channel.c_str(), c.expected_type.c_str(),
             ok ? "ok" : "MISMATCH", c.decoded);
    if (c.mismatched > 0) o += fmt(", %" PRId64 " of another type (%s)", c.mismatched,
                                   c.type.empty() ? "unknown" : c.type.c_str());
    if (c.undecodable > 0) o += fmt(", %" PRId64 " undecodable", c.undecodable);
    o += "\n";
    if (c.lidar.scans > 0) {
      o += fmt("  %-22s    beams %d..%d (mean %.1f), beam times span %.3f ms (median), thetas %s, "
               "%.1f%% no-return\n",
               "", c.lidar.min_beams, c.lidar.max_beams, c.lidar.mean_beams, c.lidar.median_time_span_ms,
               c.lidar.ascending >= c.lidar.descending ? "ascending" : "descending", 100.0 * c.lidar.zero_range_share);
    }
  }
  return o;
}

std::string summary_json(const LogSummary& s) {
  nlohmann::json j;
  j["path"] = s.path;
  j["file_bytes"] = s.file_bytes;
  j["events"] = s.events;
  j["first_utime"] = s.first_utime;
  j["last_utime"] = s.last_utime;
  j["duration_s"] = s.duration_s();
  j["truncated"] = s.truncated;
  if (s.truncated) j["truncation"] = s.truncation;
  j["skipped_bytes"] = s.skipped_bytes;
  j["warnings"] = s.warnings;
  j["channels"] = nlohmann::json::array();
  for (const auto& c : s.channels) {
    nlohmann::json cj = {{"channel", c.channel}, {"type", c.type}, {"count", c.count}, {"rate_hz", c.rate_hz()},
                         {"bytes", c.bytes}, {"first_utime", c.first_utime}, {"last_utime", c.last_utime},
                         {"other_fingerprints", c.other_fingerprints}};
    if (!c.expected_type.empty()) {
      cj["check"] = {{"expected_type", c.expected_type}, {"decoded", c.decoded}, {"mismatched", c.mismatched},
                     {"undecodable", c.undecodable}};
    }
    if (c.lidar.scans > 0) {
      cj["lidar"] = {{"scans", c.lidar.scans}, {"min_beams", c.lidar.min_beams}, {"max_beams", c.lidar.max_beams},
                     {"mean_beams", c.lidar.mean_beams}, {"median_time_span_ms", c.lidar.median_time_span_ms},
                     {"thetas_ascending", c.lidar.ascending}, {"thetas_descending", c.lidar.descending},
                     {"zero_range_share", c.lidar.zero_range_share}};
    }
    j["channels"].push_back(cj);
  }
  return j.dump(2);
}

}  // namespace botlab
