#pragma once
// Records an ExploreLoop run as an LCM log (the channels the viewer renders: LIDAR, ODOMETRY, TRUE_POSE,
// SLAM_POSE, SLAM_MAP, CONTROLLER_PATH, EXPLORATION_STATUS). Messages are kept in memory and written sorted
// by utime at save() (the loop hands a tick's odometry before its scans), so the log is in time order.
#include <cstdint>
#include <string>
#include <vector>

#include "common/channels.hpp"
#include "explore/explore_loop.hpp"

namespace botlab {

class ExploreLogRecorder {
 public:
  explicit ExploreLogRecorder(ChannelNames channels = {}) : ch_(std::move(channels)) {}
  // Taps that record into this object (which must outlive the loop's run()).
  ExploreTaps taps();
  // Writes the log (throws std::runtime_error naming the file when it cannot be written).
  void save(const std::string& path);
  std::size_t size() const { return events_.size(); }

 private:
  struct Event {
    int64_t utime;
    const std::string* channel;
    std::vector<uint8_t> data;
  };
  template <class Msg>
  void add(const std::string& channel, int64_t utime, const Msg& msg) {
    Event e{utime, &channel, std::vector<uint8_t>(msg.getEncodedSize())};
    msg.encode(e.data.data(), 0, static_cast<int>(e.data.size()));
    events_.push_back(std::move(e));
  }
  ChannelNames ch_;
  std::vector<Event> events_;
};

}  // namespace botlab
