#include "common/lcm_log.hpp"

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

bool LogReader::step() {
  const lcm::LogEvent* ev = log_->readNextEvent();
  if (ev == nullptr) {
    if (last_good_pos_ < file_size_) {
      stats_.truncated = true;
      warn_once("#truncated", "the log ends in the middle of an event at byte " + std::to_string(last_good_pos_) +
                                  " of " + std::to_string(file_size_) + "; the rest is ignored");
    }
    return false;
  }
  last_good_pos_ = std::ftell(log_->getFilePtr());
  if (stats_.events == 0) stats_.first_utime = ev->timestamp;
  stats_.last_utime = ev->timestamp;
  ++stats_.events;
  auto it = handlers_.find(ev->channel);
  if (it != handlers_.end()) it->second(ev->data, ev->datalen, ev->timestamp);
  return true;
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
