#include "botgui/lcm_feed.hpp"

#include <vector>

namespace botlab::gui {

// LCM 1.3's C++ API subscribes member functions; one small handler object holds them.
struct LcmFeed::Handlers {
  StateModel* model;
  ChannelNames ch;
  std::vector<lcm::Subscription*> subs;

  void map(const lcm::ReceiveBuffer* rb, const std::string&, const occupancy_grid_t* m) {
    model->note_event_time(rb->recv_utime);
    model->on_map(*m);
  }
  void scan(const lcm::ReceiveBuffer* rb, const std::string&, const lidar_t* m) {
    model->note_event_time(rb->recv_utime);
    model->on_scan(*m);
  }
  void pose(const lcm::ReceiveBuffer* rb, const std::string& channel, const pose_xyt_t* m) {
    model->note_event_time(rb->recv_utime);
    model->on_pose(channel == ch.true_pose ? PoseSource::kTrue : PoseSource::kSlam, *m);
  }
  void odometry(const lcm::ReceiveBuffer* rb, const std::string&, const odometry_t* m) {
    model->note_event_time(rb->recv_utime);
    model->on_odometry(*m);
  }
  void particles(const lcm::ReceiveBuffer* rb, const std::string&, const particles_t* m) {
    model->note_event_time(rb->recv_utime);
    model->on_particles(*m);
  }
  void path(const lcm::ReceiveBuffer* rb, const std::string&, const robot_path_t* m) {
    model->note_event_time(rb->recv_utime);
    model->on_path(*m);
  }
  void status(const lcm::ReceiveBuffer* rb, const std::string&, const exploration_status_t* m) {
    model->note_event_time(rb->recv_utime);
    model->on_status(*m);
  }
};

LcmFeed::LcmFeed(lcm::LCM& lcm, const ChannelNames& channels, StateModel* model)
    : lcm_(lcm), handlers_(new Handlers{model, channels, {}}) {
  Handlers* h = handlers_.get();
  auto& s = h->subs;
  s.push_back(lcm_.subscribe(channels.slam_map, &Handlers::map, h));
  s.push_back(lcm_.subscribe(channels.lidar, &Handlers::scan, h));
  s.push_back(lcm_.subscribe(channels.true_pose, &Handlers::pose, h));
  s.push_back(lcm_.subscribe(channels.slam_pose, &Handlers::pose, h));
  s.push_back(lcm_.subscribe(channels.odometry, &Handlers::odometry, h));
  s.push_back(lcm_.subscribe(channels.slam_particles, &Handlers::particles, h));
  s.push_back(lcm_.subscribe(channels.controller_path, &Handlers::path, h));
  s.push_back(lcm_.subscribe(channels.exploration_status, &Handlers::status, h));
  // Only the latest map and scan matter: drop a backlog instead of drawing stale ones.
  for (lcm::Subscription* sub : s) {
    if (sub != nullptr) sub->setQueueCapacity(100);
  }
}

LcmFeed::~LcmFeed() {
  for (lcm::Subscription* sub : handlers_->subs) {
    if (sub != nullptr) lcm_.unsubscribe(sub);
  }
}

}  // namespace botlab::gui
