#pragma once
// The soak run: the simulator drives the obstacle-arena circuit over and over while an
// estimator tracks it, in one of two modes:
//  - localization: Monte Carlo localization (on the world's ground-truth map) with a mapper building a
//    map from the estimated poses;
//  - full SLAM: SlamSystem in full SLAM mode (what slam_main runs without a mode flag), fed the
//    simulator's LIDAR and ODOMETRY messages, building its own map from nothing. Over 30 minutes this is
//    a test of drift: nothing ties the map to the world but the scans themselves.
// Reports the localization error against the simulator's truth per simulated minute, the final map's
// correlation with the ground truth, and the process's peak memory (VmHWM) and current memory (VmRSS)
// at chosen minutes. Used by soak_test.cpp (short runs) and soak_main.cpp (scripts/soak.sh, 30 minutes).
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/lcm_convert.hpp"
#include "reliability_sim.hpp"
#include "slam/map_metrics.hpp"
#include "slam/mapping.hpp"
#include "slam/slam_lcm.hpp"
#include "slam/slam_system.hpp"

namespace botlab_test {

// A "VmHWM:" / "VmRSS:" line of /proc/self/status in kB (0 when unavailable).
inline long proc_status_kb(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return std::atol(line.c_str() + key.size() + 1);
  return 0;
}

enum class SoakMode { kLocalization, kFullSlam };
inline const char* soak_mode_name(SoakMode m) { return m == SoakMode::kFullSlam ? "full SLAM" : "localization"; }

struct SoakParams {
  SoakMode mode = SoakMode::kLocalization;
  double minutes = 2.0;                   // simulated minutes
  std::vector<double> memory_at_minutes;  // when to sample memory (e.g. 5 and 30)
  uint32_t seed = 3;
  int num_particles = 0;  // 0: slam_main's default for the mode (1000 localization, 300 full SLAM)
};

struct SoakMinute {
  int minute = 0;  // 1-based: the minute that ended
  int scans = 0;
  double mean_error_m = 0, max_error_m = 0, max_heading_error_rad = 0;
};

struct SoakMemory {
  double minute = 0;
  long vm_hwm_kb = 0, vm_rss_kb = 0;
};

struct SoakReport {
  std::vector<SoakMinute> minutes;
  std::vector<SoakMemory> memory;
  int scans = 0, laps = 0, lost_scans = 0;
  int64_t scans_mapped = 0;  // full SLAM: scans added to the map
  // Full SLAM: what SlamSystem keeps by design, growing with the run: its trajectory (one pose per
  // scan, for trajectory.tum at the end), in kB of allocated capacity.
  long trajectory_kb = 0;
  double mean_error_m = 0, max_error_m = 0;
  double map_correlation = 0;
  bool route_failed = false;
};

// One estimate scored against the truth at its scan's end.
struct SoakEstimate {
  int64_t utime = 0;
  botlab::Pose2D estimate, truth;
  bool lost = false;
};

// What the soak drives: scans in, scored estimates out (possibly later than their scan, as SlamSystem
// waits for the odometry to pass a scan's end).
class SoakTracker {
 public:
  virtual ~SoakTracker() = default;
  virtual void on_scan(const botlab::SimScan& s, std::vector<SoakEstimate>* out) = 0;
  virtual const botlab::OccupancyGrid& map() const = 0;
  virtual int64_t scans_mapped() const { return 0; }
  virtual long trajectory_kb() const { return 0; }
};

// MCL on the ground-truth map, and a map built from its estimates.
class LocalizationTracker : public SoakTracker {
 public:
  LocalizationTracker(const SimRun& run, const botlab::ParticleFilterParams& pp)
      : run_(run), pf_(make_filter(run, pp)), map_(run.sim().world().ground_truth().geometry()) {}
  void on_scan(const botlab::SimScan& s, std::vector<SoakEstimate>* out) override {
    const auto o0 = run_.odom_at(s.scan.start_utime()), o1 = run_.odom_at(s.scan.end_utime());
    if (!o0 || !o1) return;
    const botlab::Pose2D est = pf_.update(s.scan, *o0, *o1);
    // Map with the estimate: the pose at the scan's start follows from the odometry's motion over the scan.
    mapper_.update(s.scan, botlab::compose(est, botlab::relative(*o1, *o0)), est, &map_);
    out->push_back({s.scan.end_utime(), est, s.true_end.pose, pf_.quality().updated && pf_.quality().lost});
  }
  const botlab::OccupancyGrid& map() const override { return map_; }

 private:
  const SimRun& run_;
  botlab::ParticleFilter pf_;
  botlab::OccupancyGrid map_;  // same frame and size as the truth, all unknown at first
  botlab::Mapper mapper_;
};

// SlamSystem in full SLAM mode, fed the simulator's messages as slam_main would receive them.
class FullSlamTracker : public SoakTracker {
 public:
  FullSlamTracker(SimRun* run, const botlab::ParticleFilterParams& pp) {
    botlab::SlamParams p;
    p.mode = botlab::SlamMode::kFullSlam;
    p.pf = pp;
    p.initial_pose = run->sim().true_pose();  // the map's frame is the world's
    p.map_every_n_scans = 0;                  // nobody listens: publish only at the end
    p.particles_every_n_scans = 0;
    botlab::SlamOutputs o;
    o.pose = [this](const botlab::TimedPose& p, int64_t) { on_pose(p.utime); };
    o.warning = [](const std::string& w) { std::fprintf(stderr, "soak: SLAM: %s\n", w.c_str()); };
    slam_ = std::make_unique<botlab::SlamSystem>(p, std::move(o));
    run->set_odometry_sink([this](const botlab::TimedPose& tp) { botlab::feed_odometry(*slam_, botlab::odometry_to_msg(tp), tp.utime); });
  }
  void on_scan(const botlab::SimScan& s, std::vector<SoakEstimate>* out) override {
    truth_[s.scan.utime] = s.true_end.pose;
    out_ = out;
    botlab::feed_lidar(*slam_, botlab::scan_to_msg(s.scan), s.scan.utime);
    out_ = nullptr;
  }
  const botlab::OccupancyGrid& map() const override { return slam_->map(); }
  int64_t scans_mapped() const override { return slam_->stats().scans_mapped; }
  long trajectory_kb() const override {
    return static_cast<long>(slam_->trajectory().capacity() * sizeof(botlab::TimedPose) / 1024);
  }

 private:
  void on_pose(int64_t utime) {
    const auto it = truth_.find(utime);
    if (it == truth_.end() || out_ == nullptr || slam_->trajectory().empty()) return;
    const botlab::FilterQuality& q = slam_->filter_quality();
    out_->push_back({utime, slam_->trajectory().back().pose, it->second, q.updated && q.lost});
    // Scans up to this one are done (processed or dropped): forget their truth.
    for (auto j = truth_.begin(); j != truth_.end();) j = j->first <= utime ? truth_.erase(j) : std::next(j);
  }

  std::unique_ptr<botlab::SlamSystem> slam_;
  std::unordered_map<int64_t, botlab::Pose2D> truth_;  // true pose at the end of each scan not yet scored
  std::vector<SoakEstimate>* out_ = nullptr;
};

inline SoakReport run_soak(const SoakParams& sp, const std::function<void(const SoakMinute&)>& on_minute = {}) {
  SimRunParams rp;
  rp.seed = sp.seed;
  rp.repeat_route = true;
  SimRun run(rp);
  botlab::ParticleFilterParams pp;
  pp.num_particles = sp.num_particles > 0 ? sp.num_particles : (sp.mode == SoakMode::kFullSlam ? 300 : 1000);
  pp.seed = sp.seed;
  std::unique_ptr<SoakTracker> tracker;
  if (sp.mode == SoakMode::kFullSlam)
    tracker = std::make_unique<FullSlamTracker>(&run, pp);
  else
    tracker = std::make_unique<LocalizationTracker>(run, pp);

  SoakReport r;
  const int64_t t_start = run.sim().utime();
  const int64_t t_end = t_start + static_cast<int64_t>(sp.minutes * 60e6);
  std::size_t next_memory = 0;
  SoakMinute cur;
  cur.minute = 1;
  double sum_all = 0, sum_cur = 0;
  botlab::SimScan s;
  std::vector<SoakEstimate> done;
  const auto close_minute = [&] {
    cur.mean_error_m = cur.scans > 0 ? sum_cur / cur.scans : 0.0;
    r.minutes.push_back(cur);
    if (on_minute) on_minute(cur);
    cur = SoakMinute{};
    cur.minute = static_cast<int>(r.minutes.size()) + 1;
    sum_cur = 0;
  };
  while (run.next(&s) && s.scan.end_utime() <= t_end) {
    const double minute_now = (s.scan.end_utime() - t_start) / 60e6;
    while (next_memory < sp.memory_at_minutes.size() && minute_now >= sp.memory_at_minutes[next_memory]) {
      r.memory.push_back({sp.memory_at_minutes[next_memory], proc_status_kb("VmHWM"), proc_status_kb("VmRSS")});
      ++next_memory;
    }
    done.clear();
    tracker->on_scan(s, &done);
    for (const SoakEstimate& e : done) {
      // Minute k holds the estimates of times in (k-1, k].
      while ((e.utime - t_start) / 60e6 > cur.minute) close_minute();
      const double err = botlab::distance(e.estimate, e.truth);
      const double h = std::fabs(botlab::angle_diff(e.estimate.theta, e.truth.theta));
      ++r.scans;
      r.lost_scans += e.lost;
      sum_all += err;
      r.max_error_m = std::max(r.max_error_m, err);
      ++cur.scans;
      sum_cur += err;
      cur.max_error_m = std::max(cur.max_error_m, err);
      cur.max_heading_error_rad = std::max(cur.max_heading_error_rad, h);
    }
  }
  if (cur.scans > 0) close_minute();
  while (next_memory < sp.memory_at_minutes.size()) {  // a sample at the very end (e.g. minute 30)
    r.memory.push_back({sp.memory_at_minutes[next_memory], proc_status_kb("VmHWM"), proc_status_kb("VmRSS")});
    ++next_memory;
  }
  r.mean_error_m = r.scans > 0 ? sum_all / r.scans : 0.0;
  r.laps = run.laps();
  r.route_failed = run.failed();
  r.scans_mapped = tracker->scans_mapped();
  r.trajectory_kb = tracker->trajectory_kb();
  r.map_correlation = botlab::map_correlation(tracker->map(), run.sim().world().ground_truth());
  return r;
}

}  // namespace botlab_test
