#pragma once
// Adapter: subscribes the viewer's channels on a live LCM connection and feeds a StateModel.
#include <memory>

#include <lcm/lcm-cpp.hpp>

#include "botgui/state_model.hpp"
#include "common/channels.hpp"

namespace botlab::gui {

class LcmFeed {
 public:
  // Subscribes LIDAR, ODOMETRY, TRUE_POSE, SLAM_POSE, SLAM_MAP, SLAM_PARTICLES, CONTROLLER_PATH and
  // EXPLORATION_STATUS (names from `channels`). Messages go to *model from within lcm.handle().
  LcmFeed(lcm::LCM& lcm, const ChannelNames& channels, StateModel* model);
  ~LcmFeed();
  LcmFeed(const LcmFeed&) = delete;
  LcmFeed& operator=(const LcmFeed&) = delete;

 private:
  struct Handlers;
  lcm::LCM& lcm_;
  std::unique_ptr<Handlers> handlers_;
};

}  // namespace botlab::gui
