#include "common/lcm_log.hpp"

#include <sys/stat.h>

#include <cstring>
#include <iostream>

namespace botlab {

LogReader::LogReader(const std::string& path) : path_(path) {
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (probe == nullptr) throw std::runtime_error(path + ": cannot open log file (" + std::strerror(errno) + ")");
  std::fseek(probe, 0, SEEK_END);
  file_size_ = std::ftell(probe);
  std::fclose(probe);
  log_ = std::make_unique<lcm::LogFile>(path, "r");
  if (!log_->good()) throw std::runtime_error(path + ": not a readable LCM log file");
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

uint64_t read_be(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}
}  // namespace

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
    const bool lengths_ok = channel_len > 0 && channel_len < kMaxChannelLength && data_len >= 0;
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

LogWriter::LogWriter(const std::string& path) : path_(path) {
  log_ = std::make_unique<lcm::LogFile>(path, "w");
  if (!log_->good()) throw std::runtime_error(path + ": cannot create log file");
}

void LogWriter::write_raw(const std::string& channel, int64_t log_utime, const void* data, int len) {
  lcm::LogEvent ev;
  ev.eventnum = next_event_++;
  ev.timestamp = log_utime;
  ev.channel = channel;
  ev.datalen = len;
  ev.data = const_cast<void*>(data);
  if (log_->writeEvent(&ev) != 0) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace botlab
