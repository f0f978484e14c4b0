#include "botgui/lcm_log_replay.hpp"

#include <limits>

namespace botlab::gui {

// One log with at most one decoded event waiting to be fed (merging needs to see each log's next time).
struct LogReplay::Source {
  std::unique_ptr<LogReader> reader;
  bool done = false;
  bool pending = false;
  int64_t pending_utime = 0;
  std::function<void()> pending_fn;
};

LogReplay::LogReplay(const std::vector<std::string>& paths, const ChannelNames& ch, StateModel* model)
    : model_(model) {
  for (const std::string& path : paths) {
    auto src = std::make_unique<Source>();
    src->reader = std::make_unique<LogReader>(path);
    Source* s = src.get();
    // Each handler parks the decoded message; step() feeds it when its time comes.
    auto park = [s](int64_t ts, std::function<void()> fn) {
      s->pending = true;
      s->pending_utime = ts;
      s->pending_fn = std::move(fn);
    };
    LogReader& r = *s->reader;
    r.on<occupancy_grid_t>(ch.slam_map, [park, model](const occupancy_grid_t& m, int64_t ts) {
      park(ts, [model, m] { model->on_map(m); });
    });
    r.on<lidar_t>(ch.lidar, [park, model](const lidar_t& m, int64_t ts) {
      park(ts, [model, m] { model->on_scan(m); });
    });
    r.on<pose_xyt_t>(ch.true_pose, [park, model](const pose_xyt_t& m, int64_t ts) {
      park(ts, [model, m] { model->on_pose(PoseSource::kTrue, m); });
    });
    r.on<pose_xyt_t>(ch.slam_pose, [park, model](const pose_xyt_t& m, int64_t ts) {
      park(ts, [model, m] { model->on_pose(PoseSource::kSlam, m); });
    });
    r.on<odometry_t>(ch.odometry, [park, model](const odometry_t& m, int64_t ts) {
      park(ts, [model, m] { model->on_odometry(m); });
    });
    r.on<particles_t>(ch.slam_particles, [park, model](const particles_t& m, int64_t ts) {
      park(ts, [model, m] { model->on_particles(m); });
    });
    r.on<robot_path_t>(ch.controller_path, [park, model](const robot_path_t& m, int64_t ts) {
      park(ts, [model, m] { model->on_path(m); });
    });
    r.on<exploration_status_t>(ch.exploration_status, [park, model](const exploration_status_t& m, int64_t ts) {
      park(ts, [model, m] { model->on_status(m); });
    });
    sources_.push_back(std::move(src));
  }
}

LogReplay::~LogReplay() = default;

void LogReplay::fill(Source& s) {
  while (!s.pending && !s.done) {
    if (!s.reader->step()) s.done = true;
  }
}

bool LogReplay::next_time(int64_t* utime) {
  bool any = false;
  int64_t best = std::numeric_limits<int64_t>::max();
  for (auto& s : sources_) {
    fill(*s);
    if (s->pending && s->pending_utime < best) {
      best = s->pending_utime;
      any = true;
    }
  }
  if (any) *utime = best;
  return any;
}

bool LogReplay::step() {
  Source* best = nullptr;
  for (auto& s : sources_) {
    fill(*s);
    if (s->pending && (best == nullptr || s->pending_utime < best->pending_utime)) best = s.get();
  }
  if (best == nullptr) return false;
  best->pending = false;
  model_->note_event_time(best->pending_utime);
  last_fed_ = best->pending_utime;
  std::function<void()> fn = std::move(best->pending_fn);
  fn();
  return true;
}

void LogReplay::run_until(int64_t utime) {
  int64_t t = 0;
  while (next_time(&t) && t <= utime) step();
}

void LogReplay::run_to_end() {
  while (step()) {
  }
}

int64_t LogReplay::first_utime() {
  int64_t best = std::numeric_limits<int64_t>::max();
  bool any = false;
  for (auto& s : sources_) {
    fill(*s);
    const LogReadStats& st = s->reader->stats();
    if (st.events > 0) {
      best = std::min(best, st.first_utime);
      any = true;
    }
  }
  return any ? best : 0;
}

std::vector<LogReadStats> LogReplay::stats() const {
  std::vector<LogReadStats> out;
  for (const auto& s : sources_) out.push_back(s->reader->stats());
  return out;
}

}  // namespace botlab::gui
