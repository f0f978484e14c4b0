#pragma once
// Graph SLAM for long logs (the approach of Cartographer / Karto, reduced to its core):
//  - scan-matching odometry: each node scan is matched (slam/scan_matcher.hpp) against a rolling local
//    map made of the end points of the last `local_map_nodes` nodes at their current estimates, from
//    the guess that wheel odometry gives;
//  - a pose graph (slam/pose_graph.hpp): a node per scan that moved at least node_min_distance_m or
//    node_min_angle_rad by odometry; edges between consecutive nodes from the scan match;
//  - loop closing (slam/loop_closer.hpp, shared with full SLAM): nodes are grouped into submaps of
//    `submap_nodes` scans, each a likelihood grid in the frame of its first node; every
//    `loop_every_nodes`-th node is matched against finished submaps passing within
//    loop_search_radius_m of it (by the current estimate) with a wide window, and a match scoring at
//    least loop_min_score becomes a Huber-weighted edge; the graph is optimised after every
//    `optimize_every_closures` closures and at the end.
// The first scan is the origin (0, 0, 0) (docs/design.md section 3). A scan that makes no node gets the pose of the last node composed with the odometry since it.
// The map is built from the node scans at their poses by slam/scan_match_slam.hpp (full SLAM's front end).
// Plain library: feed scans with odometry, read poses and the node scans.
#include <cstdint>
#include <vector>

#include "common/laser_scan.hpp"
#include "common/param_schema.hpp"
#include "common/pose.hpp"
#include "slam/loop_closer.hpp"
#include "slam/moving_laser_scan.hpp"
#include "slam/pose_graph.hpp"
#include "slam/scan_matcher.hpp"

namespace botlab {

struct GraphSlamParams {
  // Nodes.
  double node_min_distance_m = 0.2;
  double node_min_angle_rad = 0.0873;   // 5 degrees
  // Beams used for matching: every match_beam_stride-th beam with range in [min, max].
  int match_beam_stride = 2;
  float min_range_m = 0.2f;
  float max_range_m = 20.0f;
  // Rolling local map.
  int local_map_nodes = 50;
  MatchGridParams local_grid{.meters_per_cell = 0.05, .sigma_m = 0.1f, .max_distance_m = 1.0f, .margin_m = 1.0};
  ScanMatchParams local_match{.window_xy_m = 0.3, .window_theta_rad = 0.1745, .xy_step_cells = 1,  // +-0.3 m, +-10 deg
                              .theta_step_rad = 0.01745, .refine = true, .refine_iterations = 20,
                              .refine_max_distance_m = 0.3, .refine_max_shift_m = 0.2};
  // Fallbacks for poor odometry (large steps between scans, odometry off by metres or tens of degrees
  // in one step). A narrow match is
  // taken when it scores at least local_accept_score and its best is not on the window's edge (an
  // edge best means the optimum may lie outside). Otherwise, for a node, a narrow match from the
  // constant-velocity guess (the last node step repeated: a robot turning in place does so in runs of
  // similar steps) and then a wide search from the odometry guess (15 cm / 2 deg steps without
  // refinement, then a fine one around its best with Gauss-Newton) run too, and the best-scoring
  // result is taken, "best" by score x motion prior (ScanMatchParams::prior_sigma_*; the largest of the
  // priors around the guesses), so that of two look-alike places the one nearer a guess wins. The
  // wide window stops at +-90 degrees: corridors look the same turned by 180.
  // On logs with good odometry the narrow match passes and nothing changes.
  double local_accept_score = 0.65;    // 0 turns the fallbacks off
  // The wide coarse stage scores on a blurred copy of the local map (built only when needed): its
  // 15 cm / 2 deg steps land up to ~10 cm and 1 deg off the true pose, where the sharp 10 cm
  // likelihood would rank the true place below a wrong one.
  MatchGridParams local_wide_grid{.meters_per_cell = 0.05, .sigma_m = 0.25f, .max_distance_m = 1.0f, .margin_m = 1.0};
  // +-1.5 m, +-90 deg with a motion prior of 1 m, 50 deg: wide enough for the step errors of very noisy
  // odometry, narrow enough that a look-alike place far from the guess loses.
  ScanMatchParams local_wide_match{.window_xy_m = 1.5, .window_theta_rad = 1.571, .xy_step_cells = 3,
                                   .theta_step_rad = 0.0349, .refine = false, .refine_iterations = 20,
                                   .refine_max_distance_m = 0.3, .refine_max_shift_m = 0.3,
                                   .prior_sigma_xy_m = 1.0, .prior_sigma_theta_rad = 0.873};
  ScanMatchParams local_wide_refine{.window_xy_m = 0.15, .window_theta_rad = 0.0524, .xy_step_cells = 1,  // +-3 deg
                                    .theta_step_rad = 0.00873, .refine = true, .refine_iterations = 20,
                                    .refine_max_distance_m = 0.3, .refine_max_shift_m = 0.3};
  // Scans that make no node are matched against the local map as well (their pose, not the graph).
  bool match_every_scan = true;
  double local_min_score = 0.3;        // below: the match is not trusted and odometry is used
  // Edge uncertainties (standard deviations).
  double match_sigma_xy_m = 0.02, match_sigma_theta_rad = 0.01;
  // A node edge from a fallback match (not the accepted narrow one) is less sure: wider and
  // Huber-weighted, so that loop closures can undo a wrong one.
  double fallback_sigma_xy_m = 0.1, fallback_sigma_theta_rad = 0.05;
  double odom_sigma_xy_m = 0.1, odom_sigma_theta_rad = 0.05;
  // Loop closing (slam/loop_closer.hpp: submaps, candidate search, coarse-then-fine match, Huber edges,
  // optimisation every few closures; its defaults were chosen on a building log).
  bool loop_closing = true;
  LoopCloserParams loop;
};

// The configuration keys (slam_main's `graph:` section), by name with docs and ranges.
ParamSchema graph_slam_param_schema(GraphSlamParams* p);

struct GraphSlamStats {
  int scans = 0, nodes = 0;
  int local_matches_rejected = 0;
  int wide_searches = 0, wide_wins = 0;  // wide fallback runs, and the runs that beat the narrow match
  int velocity_wins = 0;                 // constant-velocity guesses that beat the odometry guess
  int loop_attempts = 0, loop_closures = 0, optimizations = 0;
};

class GraphSlam {
 public:
  explicit GraphSlam(const GraphSlamParams& params = {});
  // One scan with the odometry poses at its start and end times (any odometry frame).
  void add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end);
  // Final optimisation (call once at the end of the log).
  void finish();

  // One pose per scan, stamped with the scan's utime (the pose at its start time).
  std::vector<TimedPose> trajectory() const;
  // One pose per scan at its END time, stamped with that time (slam/slam_system.hpp's convention).
  std::vector<TimedPose> end_trajectory() const;
  // The newest scan's end pose at the current graph (false before the first node).
  bool latest_end_pose(Pose2D* pose) const;
  // The node scans (rays in their end-pose frames) and their poses at the current graph.
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  const std::vector<ScanRay>& node_rays(int node) const { return nodes_[node].rays; }
  const Pose2D& node_pose(int node) const { return loop_.graph().nodes()[node]; }
  const PoseGraph& graph() const { return loop_.graph(); }
  const GraphSlamStats& stats() const { return stats_; }

 private:
  struct Node {
    std::vector<ScanRay> rays;      // in the end-pose frame (its matching end points are in loop_)
    Pose2D odom_end;
  };
  struct ScanRecord {
    int64_t utime = 0, end_utime = 0;
    int node = -1;                  // last node at or before the scan
    Pose2D from_node;               // scan's start pose in that node's frame (odometry)
    Pose2D start_to_end;            // odometry from the scan's start to its end
  };
  void add_node(const Pose2D& estimate, const Pose2D& odom_end);
  // A scan's end pose at the current graph (its node's pose, then odometry to its start and end).
  Pose2D end_pose(const ScanRecord& s) const;
  // Narrow match from the odometry guess (guesses[0]), then the fallbacks when it is not accepted:
  // narrow matches from the other guesses, then the wide search from guesses[0].
  ScanMatchResult match_local(const std::vector<Pose2D>& guesses);
  bool accepted(const ScanMatchResult& m, const Pose2D& guess) const;
  void rebuild_local_map();
  void sync_loop_stats();

  GraphSlamParams params_;
  LoopCloser loop_;                 // the pose graph, the nodes' matching points, the submaps
  std::vector<Node> nodes_;
  std::vector<ScanRecord> scans_;
  MatchGrid local_map_;
  MatchGrid local_wide_map_;        // blurred copy of local_map_, built on demand
  bool local_wide_map_stale_ = true;
  ScanMatcher local_matcher_, local_wide_matcher_, local_wide_refiner_;
  std::vector<ScanRay> rays_;       // scratch
  std::vector<Point2f> points_, local_points_;
  std::vector<Pose2D> guesses_;     // scratch
  bool last_match_fallback_ = false;  // match_local's result came from a fallback
  GraphSlamStats stats_;
};

}  // namespace botlab
