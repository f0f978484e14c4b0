#include "botgui/lcm_feed.hpp"

#include "common/lcm_subscribe.hpp"
#include "common/time_utils.hpp"

namespace botlab::gui {

// CheckedSubscriber: a message that does not decode is skipped (one warning per channel), not thrown
// out of lcm.handle(). Live messages are stamped with their arrival on this machine's clock.
struct LcmFeed::Handlers {
  explicit Handlers(lcm::LCM& lcm) : sub(lcm) {}
  CheckedSubscriber sub;
};

LcmFeed::LcmFeed(lcm::LCM& lcm, const ChannelNames& channels, StateModel* model)
    : lcm_(lcm), handlers_(new Handlers(lcm)) {
  CheckedSubscriber& s = handlers_->sub;
  const std::string true_pose = channels.true_pose;
  s.subscribe<occupancy_grid_t>(channels.slam_map, [model](const occupancy_grid_t& m, const std::string&) {
    model->note_event_time(utime_now());
    model->on_map(m);
  });
  s.subscribe<lidar_t>(channels.lidar, [model](const lidar_t& m, const std::string&) {
    model->note_event_time(utime_now());
    model->on_scan(m);
  });
  auto on_pose = [model, true_pose](const pose_xyt_t& m, const std::string& channel) {
    model->note_event_time(utime_now());
    model->on_pose(channel == true_pose ? PoseSource::kTrue : PoseSource::kSlam, m);
  };
  s.subscribe<pose_xyt_t>(channels.true_pose, on_pose);
  s.subscribe<pose_xyt_t>(channels.slam_pose, on_pose);
  s.subscribe<odometry_t>(channels.odometry, [model](const odometry_t& m, const std::string&) {
    model->note_event_time(utime_now());
    model->on_odometry(m);
  });
  s.subscribe<particles_t>(channels.slam_particles, [model](const particles_t& m, const std::string&) {
    model->note_event_time(utime_now());
    model->on_particles(m);
  });
  s.subscribe<robot_path_t>(channels.controller_path, [model](const robot_path_t& m, const std::string&) {
    model->note_event_time(utime_now());
    model->on_path(m);
  });
  s.subscribe<exploration_status_t>(channels.exploration_status,
                                    [model](const exploration_status_t& m, const std::string&) {
                                      model->note_event_time(utime_now());
                                      model->on_status(m);
                                    });
}

LcmFeed::~LcmFeed() = default;

}  // namespace botlab::gui
