#pragma once
// Test harness for the reliability tests: the simulator driving a route in a world, handing
// out its scans one at a time with the odometry buffered so the caller can interpolate it at the scan's
// start and end (as the SLAM node does), and the particle filter on the world's ground-truth map.
// The caller decides what happens to each scan (drop it, cut the odometry, kidnap the filter).
#include <cmath>
#include <deque>
#include <functional>
#include <optional>
#include <string>

#include "common/angles.hpp"
#include "common/pose.hpp"
#include "common/pose_buffer.hpp"
#include "sim/mbot_sim.hpp"
#include "sim/route.hpp"
#include "slam/particle_filter.hpp"

namespace botlab_test {

inline std::string world_path(const std::string& name) { return std::string(BOTLAB_DATA_DIR) + "/worlds/" + name; }

struct SimRunParams {
  std::string world = "obstacle.world";
  std::string route = "obstacle_circuit.route";
  std::string route_text;  // when not empty, this route (route file syntax) instead of `route`
  uint32_t seed = 3;
  double control_dt_s = 0.05;  // the driver's command period
  bool repeat_route = false;   // start the route again when it is done (soak runs)
};

class SimRun {
 public:
  explicit SimRun(const SimRunParams& p = {})
      : params_(p), sim_(botlab::load_world(world_path(p.world)), sim_params(p.seed)),
        driver_(p.route_text.empty() ? botlab::load_route(world_path(p.route))
                                     : botlab::parse_route(p.route_text, "inline route")) {
    odom_.add(botlab::TimedPose{sim_.utime(), sim_.odometry_pose()});  // the odometry starts here
  }

  // When set, odometry messages in [from, to) are not delivered (a lost ODOMETRY stream).
  void drop_odometry_between(int64_t from, int64_t to) {
    odom_gap_from_ = from;
    odom_gap_to_ = to;
  }

  // Every odometry message delivered (those already buffered first), e.g. to feed a SlamSystem.
  void set_odometry_sink(std::function<void(const botlab::TimedPose&)> sink) {
    odom_sink_ = std::move(sink);
    if (odom_sink_)
      for (const botlab::TimedPose& tp : odom_.poses()) odom_sink_(tp);
  }

  // The next completed scan, or false when the route is done (or failed).
  bool next(botlab::SimScan* out) {
    while (pending_.empty()) {
      if (done_) return false;
      const botlab::DriveCommand c = driver_.update(sim_.utime(), sim_.true_pose());
      if (c.done && params_.repeat_route) {
        driver_ = botlab::RouteDriver(driver_.route());
        ++laps_;
        continue;
      }
      if (c.done || c.failed) {
        done_ = true;
        failed_ = c.failed;
        return false;
      }
      sim_.set_command(c.v, c.w);
      sim_.step(params_.control_dt_s);
      botlab::SimOutputs o = sim_.take_outputs();
      for (const botlab::TimedPose& tp : o.odometry)
        if (tp.utime < odom_gap_from_ || tp.utime >= odom_gap_to_) {
          odom_.add(tp);
          if (odom_sink_) odom_sink_(tp);
        }
      for (botlab::SimScan& s : o.scans) pending_.push_back(std::move(s));
      odom_.drop_before(sim_.utime() - 5'000'000);
    }
    *out = std::move(pending_.front());
    pending_.pop_front();
    return true;
  }

  std::optional<botlab::Pose2D> odom_at(int64_t t) const { return odom_.at(t); }
  const botlab::MbotSim& sim() const { return sim_; }
  bool failed() const { return failed_; }
  int laps() const { return laps_; }  // completed repeats of the route

  static botlab::SimParams sim_params(uint32_t seed) {
    botlab::SimParams sp;
    sp.seed = seed;
    return sp;
  }

 private:
  SimRunParams params_;
  botlab::MbotSim sim_;
  botlab::RouteDriver driver_;
  botlab::PoseBuffer odom_;
  std::deque<botlab::SimScan> pending_;
  std::function<void(const botlab::TimedPose&)> odom_sink_;
  int64_t odom_gap_from_ = 0, odom_gap_to_ = 0;
  bool done_ = false, failed_ = false;
  int laps_ = 0;
};

// The filter on the ground-truth map of the run's world, started at the true start pose.
inline botlab::ParticleFilter make_filter(const SimRun& run, botlab::ParticleFilterParams p = {}) {
  botlab::ParticleFilter pf(p);
  pf.set_map(run.sim().world().ground_truth());
  pf.initialize_at(run.sim().true_pose());
  return pf;
}

// Position and heading error of an estimate against the truth at the scan's end.
inline double pos_error(const botlab::Pose2D& est, const botlab::SimScan& s) {
  return botlab::distance(est, s.true_end.pose);
}
inline double heading_error(const botlab::Pose2D& est, const botlab::SimScan& s) {
  return std::fabs(botlab::angle_diff(est.theta, s.true_end.pose.theta));
}

// Feeds one scan to the filter when the odometry covers it; returns false (scan skipped) otherwise.
inline bool feed(const SimRun& run, botlab::ParticleFilter* pf, const botlab::SimScan& s) {
  const auto o0 = run.odom_at(s.scan.start_utime()), o1 = run.odom_at(s.scan.end_utime());
  if (!o0 || !o1) return false;
  pf->update(s.scan, *o0, *o1);
  return true;
}

}  // namespace botlab_test
