#pragma once
// Adapter: replays one or more LCM logs into a StateModel, merged by log time (a sensor log and the
// slam.log that slam_main wrote from it). Built on common/lcm_log.hpp's LogReader.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "botgui/state_model.hpp"
#include "common/channels.hpp"
#include "common/lcm_log.hpp"

namespace botlab::gui {

class LogReplay {
 public:
  // Throws std::runtime_error naming the file when a log cannot be opened.
  LogReplay(const std::vector<std::string>& paths, const ChannelNames& channels, StateModel* model);
  ~LogReplay();

  // The log time of the next event the viewer reads (false when every log is done).
  bool next_time(int64_t* utime);
  // Feeds the earliest pending event of all logs to the model. False at the end of all logs.
  bool step();
  // Feeds every event with log time <= utime.
  void run_until(int64_t utime);
  void run_to_end();
  // The log time of the first event (the earliest over all logs; 0 when all are empty).
  int64_t first_utime();
  // The log time of the last event fed.
  int64_t last_fed_utime() const { return last_fed_; }
  // Per-log statistics (truncation, wrong types), for the executable's summary.
  std::vector<LogReadStats> stats() const;

 private:
  struct Source;
  void fill(Source& s);
  std::vector<std::unique_ptr<Source>> sources_;
  StateModel* model_;
  int64_t last_fed_ = 0;
};

}  // namespace botlab::gui
