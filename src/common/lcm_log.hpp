#pragma once
// Reading and writing LCM log files (lcm-logger's format). Writing goes through LCM's log file API;
// reading parses the format itself so corrupt bytes cost only the events they hit (see lcm_log.cpp).
// The reader dispatches typed messages by channel; a message whose fingerprint does not match the
// registered type is skipped with one warning per channel, never decoded as garbage.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "common/atomic_file.hpp"
#include "common/lcm_decode.hpp"

namespace botlab {

struct LogReadStats {
  int64_t events = 0;            // events read
  int64_t dispatched = 0;        // decoded and handed to a handler
  int64_t wrong_type = 0;        // skipped: fingerprint of another type
  int64_t undecodable = 0;       // skipped: right fingerprint, bad body
  int64_t first_utime = 0;       // log timestamps of the first and last events
  int64_t last_utime = 0;
  bool truncated = false;        // the file ended in the middle of an event
  int64_t resyncs = 0;           // corrupt event headers skipped by searching for the next sync word
  int64_t skipped_bytes = 0;     // bytes between complete events that were not part of one (corruption)
};

class LogReader {
 public:
  // Throws std::runtime_error naming the file when it cannot be opened, is not a regular file, or does
  // not start with an LCM event (not a log).
  explicit LogReader(const std::string& path);

  // Registers a handler for a channel: fn(msg, log_utime). One handler per channel (the last wins).
  template <class Msg>
  void on(const std::string& channel, std::function<void(const Msg&, int64_t)> fn) {
    handlers_[channel] = [fn, channel, this](const void* data, int len, int64_t ts) {
      Msg msg;
      if (!decode_message(data, len, &msg)) {
        if (len >= 8 && !has_fingerprint(data, Msg::getHash())) {
          ++stats_.wrong_type;
          warn_once(channel, "channel " + channel + " carries a type whose fingerprint is not " +
                                 Msg::getTypeName() + "'s; its messages are skipped");
        } else {
          ++stats_.undecodable;
          warn_once(channel + "#body", "channel " + channel + ": a message does not decode as " +
                                           Msg::getTypeName() + "; skipped");
        }
        return;
      }
      ++stats_.dispatched;
      fn(msg, ts);
    };
  }

  // Registers a handler that sees every event, raw, before the channel handlers:
  // fn(channel, data, len, log_utime). For tools that inspect logs of any type (log_info, copying).
  void on_any(std::function<void(const std::string&, const void*, int, int64_t)> fn) { any_ = std::move(fn); }

  // Reads one event and dispatches it. Returns false at the end of the file.
  bool step();
  // Reads to the end (or until keep_going() returns false).
  const LogReadStats& run(const std::function<bool()>& keep_going = {});

  const LogReadStats& stats() const { return stats_; }
  // Where warnings go (default: stderr, prefixed with the file name).
  void set_warning_sink(std::function<void(const std::string&)> sink) { warn_ = std::move(sink); }
  // Fraction of the file read so far, in [0, 1] (for progress bars).
  double progress() const;
  const std::string& path() const { return path_; }

 private:
  static bool has_fingerprint(const void* data, int64_t hash);
  bool end_of_log();
  void check_first_event();
  int64_t current_file_size();
  void warn_once(const std::string& key, const std::string& text);

  std::string path_;
  std::unique_ptr<lcm::LogFile> log_;
  int64_t file_size_ = 0;
  int64_t last_good_pos_ = 0;  // file position after the last complete event
  std::string channel_;        // the current event (reused buffers)
  std::vector<uint8_t> data_;
  std::map<std::string, std::function<void(const void*, int, int64_t)>> handlers_;
  std::function<void(const std::string&, const void*, int, int64_t)> any_;
  std::set<std::string> warned_;
  std::function<void(const std::string&)> warn_;
  LogReadStats stats_;
};

// kDirect: the file grows as events are written (a recorder others may read while it runs).
// kAtomic: events go to a temporary beside it, renamed to the path by close(), so a killed or failed
// writer never leaves a log under the final name (common/atomic_file.hpp); destroyed without close(),
// it removes the temporary.
enum class LogWriteMode { kDirect, kAtomic };

class LogWriter {
 public:
  // Throws FileWriteError (common/atomic_file.hpp) naming the file when it cannot be created.
  explicit LogWriter(const std::string& path, LogWriteMode mode = LogWriteMode::kDirect);
  // kDirect: closes unless a write failed (a failure to close is printed to stderr). kAtomic: removes
  // the temporary unless close() was called.
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  template <class Msg>
  void write(const std::string& channel, int64_t log_utime, const Msg& msg) {
    std::vector<uint8_t> buf(msg.getEncodedSize());
    msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
    write_raw(channel, log_utime, buf.data(), static_cast<int>(buf.size()));
  }
  // Throws FileWriteError naming the file when the write fails (a full disk); the writer then refuses
  // further events.
  void write_raw(const std::string& channel, int64_t log_utime, const void* data, int len);
  // Flushes and closes, checked (kAtomic: fsync and rename). Throws FileWriteError.
  void close();
  const std::string& path() const { return path_; }

 private:
  void put(const void* data, size_t len);
  std::string path_;
  std::unique_ptr<AtomicFile> atomic_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  bool closed_ = false;
  int64_t next_event_ = 0;
};

}  // namespace botlab
