#pragma once
// The soak run (issue 9, item 5): the simulator drives the obstacle-arena circuit over and over while
// Monte Carlo localization (on the world's ground-truth map) tracks it and a mapper builds a map from
// the estimated poses. Reports the localization error per simulated minute, the final map's correlation
// with the ground truth, and the process's peak memory (VmHWM) and current memory (VmRSS) at chosen
// minutes. Used by soak_test.cpp (a short run) and soak_main.cpp (scripts/soak.sh, the 30-minute run).
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "reliability_sim.hpp"
#include "slam/map_metrics.hpp"
#include "slam/mapping.hpp"

namespace botlab_test {

// A "VmHWM:" / "VmRSS:" line of /proc/self/status in kB (0 when unavailable).
inline long proc_status_kb(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return std::atol(line.c_str() + key.size() + 1);
  return 0;
}

struct SoakParams {
  double minutes = 2.0;                   // simulated minutes
  std::vector<double> memory_at_minutes;  // when to sample memory (e.g. 5 and 30)
  uint32_t seed = 3;
  int num_particles = 1000;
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
  double mean_error_m = 0, max_error_m = 0;
  double map_correlation = 0;
  bool route_failed = false;
};

inline SoakReport run_soak(const SoakParams& sp, const std::function<void(const SoakMinute&)>& on_minute = {}) {
  SimRunParams rp;
  rp.seed = sp.seed;
  rp.repeat_route = true;
  SimRun run(rp);
  botlab::ParticleFilterParams pp;
  pp.num_particles = sp.num_particles;
  pp.seed = sp.seed;
  botlab::ParticleFilter pf = make_filter(run, pp);
  const botlab::OccupancyGrid truth_map = run.sim().world().ground_truth();
  botlab::OccupancyGrid map(truth_map.geometry());  // same frame and size, all unknown
  botlab::Mapper mapper;

  SoakReport r;
  const int64_t t_start = run.sim().utime();
  const int64_t t_end = t_start + static_cast<int64_t>(sp.minutes * 60e6);
  std::size_t next_memory = 0;
  SoakMinute cur;
  cur.minute = 1;
  double sum_all = 0, sum_cur = 0;
  botlab::SimScan s;
  while (run.next(&s) && s.scan.end_utime() <= t_end) {
    const double minute_now = (s.scan.end_utime() - t_start) / 60e6;
    while (minute_now > cur.minute) {  // close the minutes that ended (minute k holds times in (k-1, k])
      cur.mean_error_m = cur.scans > 0 ? sum_cur / cur.scans : 0.0;
      r.minutes.push_back(cur);
      if (on_minute) on_minute(cur);
      cur = SoakMinute{};
      cur.minute = static_cast<int>(r.minutes.size()) + 1;
      sum_cur = 0;
    }
    while (next_memory < sp.memory_at_minutes.size() && minute_now >= sp.memory_at_minutes[next_memory]) {
      r.memory.push_back({sp.memory_at_minutes[next_memory], proc_status_kb("VmHWM"), proc_status_kb("VmRSS")});
      ++next_memory;
    }
    const auto o0 = run.odom_at(s.scan.start_utime()), o1 = run.odom_at(s.scan.end_utime());
    if (!o0 || !o1) continue;
    const botlab::Pose2D est = pf.update(s.scan, *o0, *o1);
    // Map with the estimate: the pose at the scan's start follows from the odometry's motion over the scan.
    const botlab::Pose2D est_start = botlab::compose(est, botlab::relative(*o1, *o0));
    mapper.update(s.scan, est_start, est, &map);
    const double e = pos_error(est, s), h = heading_error(est, s);
    ++r.scans;
    r.lost_scans += pf.quality().updated && pf.quality().lost;
    sum_all += e;
    r.max_error_m = std::max(r.max_error_m, e);
    ++cur.scans;
    sum_cur += e;
    cur.max_error_m = std::max(cur.max_error_m, e);
    cur.max_heading_error_rad = std::max(cur.max_heading_error_rad, h);
  }
  if (cur.scans > 0) {
    cur.mean_error_m = sum_cur / cur.scans;
    r.minutes.push_back(cur);
    if (on_minute) on_minute(cur);
  }
  while (next_memory < sp.memory_at_minutes.size()) {  // a sample at the very end (e.g. minute 30)
    r.memory.push_back({sp.memory_at_minutes[next_memory], proc_status_kb("VmHWM"), proc_status_kb("VmRSS")});
    ++next_memory;
  }
  r.mean_error_m = r.scans > 0 ? sum_all / r.scans : 0.0;
  r.laps = run.laps();
  r.route_failed = run.failed();
  r.map_correlation = botlab::map_correlation(map, truth_map);
  return r;
}

}  // namespace botlab_test
