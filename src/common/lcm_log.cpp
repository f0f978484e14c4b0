#include "common/lcm_log.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>

namespace botlab {

LogReader::LogReader(const std::string& path) : path_(path) {
  // stat first: opening a FIFO would block, and a device (/dev/zero) is no log file.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw std::runtime_error(path + ": cannot open log file (" + std::strerror(errno) + ")");
  if (S_ISDIR(st.st_mode)) throw std::runtime_error(path + ": is a directory, not an LCM log file");
  if (!S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": not a regular file (an LCM log is read from a file, not a device or pipe)");
  file_size_ = static_cast<int64_t>(st.st_size);
  log_ = std::make_unique<lcm::LogFile>(path, "r");
  if (!log_->good()) throw std::runtime_error(path + ": cannot open log file (" + std::strerror(errno) + ")");
  check_first_event();
  warn_ = [this](const std::string& w) { std::cerr << path_ << ": warning: " << w << "\n"; };
}

bool LogReader::has_fingerprint(const void* data, int64_t hash) {
  const auto* b = static_cast<const uint8_t*>(data);
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | b[i];
  return v == static_cast<uint64_t>(hash);
}

void LogReader::warn_once(const std::string& key, const std::string& text) {
  if (warned_.insert(key).second && warn_) warn_(text);
}

namespace {
constexpr uint32_t kLogSyncWord = 0xEDA1DA01u;  // starts every event of an lcm-logger file
constexpr int32_t kMaxChannelLength = 1000;     // LCM's own limit on a log event's channel name
constexpr int kEventHeaderBytes = 24;           // int64 eventnum, int64 timestamp, int32 channel, int32 data
// No botlab message comes near this (the largest, a map at the growth limit, is 64 MB): a longer event
// is a corrupt header, never an allocation.
constexpr int32_t kMaxEventDataBytes = 256 << 20;

uint64_t read_be(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}
}  // namespace

// lcm-logger writes an event at byte 0. A file with no sync word and possible event header in its first
// kProbeBytes (a text file, an image, a copy of /dev/zero) is not a log, and is refused before the
// resynchronising reader would scan all of it for events that are not there. Some leading garbage is
// allowed: step() skips it, as it skips corrupt bytes between events.
void LogReader::check_first_event() {
  if (file_size_ == 0) return;  // an empty log: no events
  constexpr size_t kProbeBytes = 64 * 1024;
  std::FILE* f = log_->getFilePtr();
  std::vector<uint8_t> b(kProbeBytes + 4 + kEventHeaderBytes);
  const size_t n = std::fread(b.data(), 1, b.size(), f);
  std::rewind(f);
  bool rejected = false;
  for (size_t i = 0; i + 4 <= std::min(n, kProbeBytes + 4); ++i) {
    if (static_cast<uint32_t>(read_be(&b[i], 4)) != kLogSyncWord) continue;
    // A log of one event cut inside its header: reported as truncation.
    if (i + 4 + kEventHeaderBytes > n) {
      if (!rejected) return;
      break;
    }
    const auto channel_len = static_cast<int32_t>(read_be(&b[i + 4 + 16], 4));
    const auto data_len = static_cast<int32_t>(read_be(&b[i + 4 + 20], 4));
    if (channel_len > 0 && channel_len < kMaxChannelLength && data_len >= 0 && data_len <= kMaxEventDataBytes)
      return;
    rejected = true;
  }
  throw std::runtime_error(path_ + ": not an LCM log file (no event in its first " +
                           std::to_string(kProbeBytes / 1024) + " KiB)");
}

// Reads events in lcm-logger's format itself (LCM's reader ends the log at the first corrupt event
// header and allocates whatever length a corrupt header claims). Like LCM's, it finds each event by
// its sync word; an event whose header is impossible (a channel length outside (0, 1000) or a body
// past the end of the file) is skipped by searching for the next sync word from just after this one,
// so corrupt bytes in the middle lose only the events they hit, and nothing is allocated from them.
bool LogReader::step() {
  std::FILE* f = log_->getFilePtr();
  for (;;) {
    uint32_t window = 0;
    int c = 0;
    while ((c = std::getc(f)) != EOF) {
      window = (window << 8) | static_cast<uint32_t>(c);
      if (window == kLogSyncWord) break;
    }
    if (c == EOF) return end_of_log();
    const int64_t header_pos = std::ftell(f);  // just after the sync word
    uint8_t h[kEventHeaderBytes];
    if (std::fread(h, 1, sizeof h, f) != sizeof h) return end_of_log();
    const auto timestamp = static_cast<int64_t>(read_be(h + 8, 8));
    const auto channel_len = static_cast<int32_t>(read_be(h + 16, 4));
    const auto data_len = static_cast<int32_t>(read_be(h + 20, 4));
    const int64_t body_pos = header_pos + kEventHeaderBytes;
    const bool lengths_ok =
        channel_len > 0 && channel_len < kMaxChannelLength && data_len >= 0 && data_len <= kMaxEventDataBytes;
    const int64_t event_end = body_pos + channel_len + static_cast<int64_t>(data_len);
    if (!lengths_ok || (event_end > file_size_ && event_end > current_file_size())) {
      ++stats_.resyncs;
      std::fseek(f, header_pos, SEEK_SET);
      continue;
    }
    channel_.resize(static_cast<size_t>(channel_len));
    data_.resize(static_cast<size_t>(data_len) + 1);  // never empty: handlers get a valid pointer
    if (std::fread(&channel_[0], 1, channel_.size(), f) != channel_.size() ||
        std::fread(data_.data(), 1, static_cast<size_t>(data_len), f) != static_cast<size_t>(data_len))
      return end_of_log();
    const int64_t event_pos = header_pos - 4;
    if (event_pos > last_good_pos_) {
      stats_.skipped_bytes += event_pos - last_good_pos_;
      warn_once("#corrupt", "corrupt data: skipped " + std::to_string(event_pos - last_good_pos_) +
                                " bytes before byte " + std::to_string(event_pos) +
                                " to the next event (further skips are counted, not reported)");
    }
    last_good_pos_ = std::ftell(f);
    if (stats_.events == 0) stats_.first_utime = timestamp;
    stats_.last_utime = timestamp;
    ++stats_.events;
    if (any_) any_(channel_, data_.data(), data_len, timestamp);
    auto it = handlers_.find(channel_);
    if (it != handlers_.end()) it->second(data_.data(), data_len, timestamp);
    return true;
  }
}

bool LogReader::end_of_log() {
  if (last_good_pos_ < current_file_size() && !stats_.truncated) {
    stats_.truncated = true;
    warn_once("#truncated", "the log ends in the middle of an event at byte " + std::to_string(last_good_pos_) +
                                " of " + std::to_string(file_size_) + "; the rest is ignored");
  }
  return false;
}

int64_t LogReader::current_file_size() {
  // A log still being written grows: measure again before calling an event too long for the file.
  struct stat st {};
  if (fstat(fileno(log_->getFilePtr()), &st) == 0) file_size_ = static_cast<int64_t>(st.st_size);
  return file_size_;
}

const LogReadStats& LogReader::run(const std::function<bool()>& keep_going) {
  while ((!keep_going || keep_going()) && step()) {
  }
  return stats_;
}

double LogReader::progress() const {
  if (file_size_ <= 0) return 1.0;
  const long pos = std::ftell(log_->getFilePtr());
  return pos < 0 ? 0.0 : static_cast<double>(pos) / static_cast<double>(file_size_);
}

LogWriter::LogWriter(const std::string& path, LogWriteMode mode) : path_(path) {
  if (mode == LogWriteMode::kAtomic) {
    atomic_ = std::make_unique<AtomicFile>(path);
  } else {
    file_ = std::fopen(path.c_str(), "wb");
    if (file_ == nullptr) throw FileWriteError(path + ": cannot create log file: " + std::strerror(errno));
  }
}

LogWriter::~LogWriter() {
  // kAtomic: an unclosed log was not finished (an error or an exception on the way): the temporary is
  // removed (AtomicFile's destructor). kDirect: every event was written whole, so what was recorded is
  // a valid log: keep it. close() is the way to learn about a failure.
  if (atomic_ || failed_ || closed_) {
    if (file_ != nullptr) std::fclose(file_);
    return;
  }
  try {
    close();
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
  }
}

void LogWriter::put(const void* data, size_t len) {
  if (atomic_) {
    atomic_->write(data, len);
    return;
  }
  if (file_ == nullptr) throw FileWriteError(path_ + ": write after close");
  errno = 0;
  if (std::fwrite(data, 1, len, file_) != len) throw FileWriteError(path_ + ": write failed: " + std::strerror(errno));
}

void LogWriter::write_raw(const std::string& channel, int64_t log_utime, const void* data, int len) {
  if (len < 0 || channel.empty() || channel.size() >= static_cast<size_t>(kMaxChannelLength))
    throw std::invalid_argument(path_ + ": cannot log an event on channel '" + channel + "' of " +
                                std::to_string(len) + " bytes");
  if (failed_) throw FileWriteError(path_ + ": an earlier write failed");
  // lcm-logger's event: sync word, event number, timestamp, channel length, data length (big-endian),
  // then the channel name (no terminator) and the data.
  uint8_t h[4 + kEventHeaderBytes];
  auto be = [&h](int at, uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) h[at + i] = static_cast<uint8_t>(v >> (8 * (bytes - 1 - i)));
  };
  be(0, kLogSyncWord, 4);
  be(4, static_cast<uint64_t>(next_event_), 8);
  be(12, static_cast<uint64_t>(log_utime), 8);
  be(20, channel.size(), 4);
  be(24, static_cast<uint64_t>(len), 4);
  try {
    put(h, sizeof h);
    put(channel.data(), channel.size());
    put(data, static_cast<size_t>(len));
  } catch (...) {
    failed_ = true;
    throw;
  }
  ++next_event_;
}

void LogWriter::close() {
  if (closed_) return;
  closed_ = true;
  if (atomic_) {
    atomic_->commit();
    return;
  }
  std::FILE* f = file_;
  file_ = nullptr;
  errno = 0;
  if (std::fflush(f) != 0) {
    const int err = errno;
    std::fclose(f);
    throw FileWriteError(path_ + ": write failed: " + std::strerror(err));
  }
  if (std::fclose(f) != 0) throw FileWriteError(path_ + ": cannot close: " + std::strerror(errno));
}

}  // namespace botlab
