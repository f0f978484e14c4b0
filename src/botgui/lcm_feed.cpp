#include "botgui/lcm_feed.hpp"

#include "common/lcm_subscribe.hpp"
#include "common/stream_clock.hpp"
#include "common/time_utils.hpp"

namespace botlab::gui {

// CheckedSubscriber: a message that does not decode is skipped (one warning per channel), not thrown
// out of lcm.handle(). Live messages are stamped with their arrival on this machine's clock. Each
// channel's stamps are checked against its recent ones (common/stream_clock.hpp): an outlier is not
// shown (a pose from the far future would stay "latest" and, in the timed-pose buffer, make every later
// pose too old to place a scan with); a restarted stream is followed.
struct LcmFeed::Handlers {
  explicit Handlers(lcm::LCM& lcm) : sub(lcm) {}
  CheckedSubscriber sub;
  ChannelClocks clocks;
  // True when the message is to be shown; a restarted pose stream restarts its track's timed poses.
  bool accept(StateModel* model, const std::string& channel, int64_t utime, const PoseSource* source = nullptr) {
    const int64_t now = utime_now();
    model->note_event_time(now);
    const StampVerdict v = clocks.check(channel, utime, now);
    if (v == StampVerdict::kOutlier) {
      model->on_refused(channel + " message stamped " + std::to_string(utime) +
                        " refused: far from the stream's recent stamps");
      return false;
    }
    if (v == StampVerdict::kRestart && source != nullptr) model->on_pose_stream_restart(*source);
    return true;
  }
};

LcmFeed::LcmFeed(lcm::LCM& lcm, const ChannelNames& channels, StateModel* model)
    : lcm_(lcm), handlers_(new Handlers(lcm)) {
  CheckedSubscriber& s = handlers_->sub;
  Handlers* h = handlers_.get();
  const std::string true_pose = channels.true_pose;
  s.subscribe<occupancy_grid_t>(channels.slam_map, [model, h](const occupancy_grid_t& m, const std::string& c) {
    if (h->accept(model, c, m.utime)) model->on_map(m);
  });
  s.subscribe<lidar_t>(channels.lidar, [model, h](const lidar_t& m, const std::string& c) {
    if (h->accept(model, c, m.utime)) model->on_scan(m);
  });
  auto on_pose = [model, h, true_pose](const pose_xyt_t& m, const std::string& channel) {
    const PoseSource src = channel == true_pose ? PoseSource::kTrue : PoseSource::kSlam;
    if (h->accept(model, channel, m.utime, &src)) model->on_pose(src, m);
  };
  s.subscribe<pose_xyt_t>(channels.true_pose, on_pose);
  s.subscribe<pose_xyt_t>(channels.slam_pose, on_pose);
  s.subscribe<odometry_t>(channels.odometry, [model, h](const odometry_t& m, const std::string& c) {
    const PoseSource src = PoseSource::kOdometry;
    if (h->accept(model, c, m.utime, &src)) model->on_odometry(m);
  });
  s.subscribe<particles_t>(channels.slam_particles, [model, h](const particles_t& m, const std::string& c) {
    if (h->accept(model, c, m.utime)) model->on_particles(m);
  });
  // Paths and the exploration status are shown as they come: their stamps order nothing here (and switch
  // between the wall clock and the message clock as the exploration starts).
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
