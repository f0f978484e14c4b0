#include "explore/explore_report.hpp"

#include <cstdio>

namespace botlab {

bool meets_targets(const ExploreResult& r, const ExploreTargets& t) {
  return r.completed && r.coverage >= t.min_coverage && r.correlation >= t.min_correlation &&
         r.collisions <= t.max_collisions && r.final_distance_m <= t.max_final_distance_m;
}

nlohmann::json result_to_json(const ExploreResult& r, const ExploreTargets& t) {
  nlohmann::json j;
  j["completed"] = r.completed;
  j["final_state"] = r.final_state;
  j["reason"] = r.reason;
  j["exploration_time_s"] = r.exploration_time_s;
  j["sim_time_s"] = r.sim_time_s;
  j["coverage"] = r.coverage;
  j["correlation"] = r.correlation;
  j["correlation_reachable"] = r.correlation_reachable;
  j["final_distance_m"] = r.final_distance_m;
  j["final_slam_distance_m"] = r.final_slam_distance_m;
  j["final_pose_error_m"] = r.final_pose_error_m;
  j["max_pose_error_m"] = r.max_pose_error_m;
  j["collisions"] = r.collisions;
  j["distance_driven_m"] = r.distance_driven_m;
  j["scans"] = r.scans;
  j["paths"] = r.paths;
  j["wall_time_s"] = r.wall_time_s;
  j["real_time_factor"] = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
  j["final_true_pose"] = {r.final_true.x, r.final_true.y, r.final_true.theta};
  j["final_slam_pose"] = {r.final_slam.x, r.final_slam.y, r.final_slam.theta};
  j["meets_targets"] = meets_targets(r, t);
  return j;
}

std::string result_to_text(const std::string& name, const ExploreResult& r, const ExploreTargets& t) {
  char b[1024];
  std::snprintf(b, sizeof b,
                "%s: %s%s%s\n"
                "  exploration time   %8.1f s (simulated; %.1f s wall, %.0fx real time)\n"
                "  coverage           %8.3f   (target >= %.2f)\n"
                "  map correlation    %8.3f   (target >= %.2f; %.3f against the reachable truth)\n"
                "  final distance     %8.3f m (true pose to (0,0); target <= %.2f; SLAM says %.3f m)\n"
                "  SLAM pose error    %8.3f m at the end, %.3f m max over the scans\n"
                "  collisions         %8d\n"
                "  distance driven    %8.2f m\n"
                "  targets            %s\n",
                name.c_str(), r.completed ? "COMPLETE" : r.final_state.c_str(), r.reason.empty() ? "" : ": ",
                r.reason.c_str(), r.exploration_time_s, r.wall_time_s,
                r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0, r.coverage, t.min_coverage, r.correlation,
                t.min_correlation, r.correlation_reachable, r.final_distance_m, t.max_final_distance_m, r.final_slam_distance_m,
                r.final_pose_error_m, r.max_pose_error_m, r.collisions, r.distance_driven_m,
                meets_targets(r, t) ? "MET" : "NOT MET");
  return b;
}

}  // namespace botlab
