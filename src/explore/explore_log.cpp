#include "explore/explore_log.hpp"

#include <algorithm>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"

namespace botlab {

ExploreTaps ExploreLogRecorder::taps() {
  ExploreTaps t;
  t.lidar = [this](const lidar_t& m) { add(ch_.lidar, m.utime, m); };
  t.odometry = [this](const TimedPose& p) { add(ch_.odometry, p.utime, odometry_to_msg(p)); };
  t.true_pose = [this](const TimedPose& p) { add(ch_.true_pose, p.utime, pose_to_msg(p)); };
  t.slam_pose = [this](const pose_xyt_t& m) { add(ch_.slam_pose, m.utime, m); };
  t.slam_map = [this](const occupancy_grid_t& m) { add(ch_.slam_map, m.utime, m); };
  t.path = [this](const robot_path_t& m) { add(ch_.controller_path, m.utime, m); };
  t.status = [this](const exploration_status_t& m) { add(ch_.exploration_status, m.utime, m); };
  return t;
}

void ExploreLogRecorder::save(const std::string& path) {
  std::stable_sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) { return a.utime < b.utime; });
  LogWriter w(path, LogWriteMode::kAtomic);
  for (const Event& e : events_) w.write_raw(*e.channel, e.utime, e.data.data(), static_cast<int>(e.data.size()));
  w.close();  // renamed into place, every write checked
}

}  // namespace botlab
