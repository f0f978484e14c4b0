#include "slam/slam_lcm.hpp"

#include "common/lcm_convert.hpp"
#include "slam/occupancy_grid_msg.hpp"

namespace botlab {

void feed_lidar(SlamSystem& system, const lidar_t& msg, int64_t event_utime) {
  system.on_scan(scan_message_from_msg(msg), event_utime);
}

void feed_lidar_dropped(SlamSystem& system, const lidar_t& msg, int64_t event_utime) {
  system.on_scan_dropped(msg.utime, event_utime);
}

void feed_pose(SlamSystem& system, const pose_xyt_t& msg, int64_t event_utime) {
  system.on_pose(timed_pose_from_msg(msg), event_utime);
}

void feed_odometry(SlamSystem& system, const odometry_t& msg, int64_t event_utime) {
  system.on_odometry(timed_pose_from_msg(msg), event_utime);
}

particles_t particles_to_msg(const std::vector<Particle>& ps, int64_t utime) {
  particles_t msg;
  msg.utime = utime;
  msg.num_particles = static_cast<int32_t>(ps.size());
  msg.particles.resize(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    msg.particles[i].pose = pose_to_msg({utime, ps[i].pose});
    msg.particles[i].parent_pose = pose_to_msg({utime, ps[i].parent_pose});
    msg.particles[i].weight = ps[i].weight;
  }
  return msg;
}

SlamOutputs message_outputs(SlamMessageOutputs sinks) {
  SlamOutputs o;
  if (sinks.pose)
    o.pose = [f = std::move(sinks.pose)](const TimedPose& p, int64_t t) { f(pose_to_msg(p), t); };
  if (sinks.map)
    o.map = [f = std::move(sinks.map)](const OccupancyGrid& m, int64_t utime, int64_t t) { f(grid_to_msg(m, utime), t); };
  if (sinks.particles)
    o.particles = [f = std::move(sinks.particles)](const std::vector<Particle>& ps, int64_t utime, int64_t t) {
      f(particles_to_msg(ps, utime), t);
    };
  o.warning = std::move(sinks.warning);
  return o;
}

}  // namespace botlab
