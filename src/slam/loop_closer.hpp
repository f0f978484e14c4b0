#pragma once
// Loop closing on a pose graph (the back end shared by graph SLAM, slam/graph_slam.hpp, and full SLAM,
// slam/slam_system.hpp): the front end adds nodes (a pose estimate and the node scan's matching end
// points in its own frame) and the edges between consecutive nodes; the loop closer
//  - groups nodes into submaps of `submap_nodes` consecutive nodes, each a likelihood grid (MatchGrid)
//    in the frame of its first node, built when the submap is full;
//  - every `loop_every_nodes`-th node is matched against the finished submaps (all but the newest
//    loop_skip_recent_submaps, which still overlap the front end's local map) with a node within
//    loop_search_radius_m of it by the current estimate: a coarse search (loop_match, no refinement)
//    from the current estimate, then a fine one around its best with Gauss-Newton (loop_refine_match);
//    a refined match scoring at least loop_min_score becomes a Huber-weighted edge from the submap's
//    first node;
//  - optimises the graph (Gauss-Newton, slam/pose_graph.hpp) after every optimize_every_closures
//    closures and at finish().
// It also gives the front end the points of its last nodes at their current estimates (its rolling
// local map). Plain library.
#include <vector>

#include "common/pose.hpp"
#include "slam/pose_graph.hpp"
#include "slam/scan_matcher.hpp"

namespace botlab {

struct LoopCloserParams {
  int submap_nodes = 40;               // Intel: 20 and 40 equal in accuracy, 40 is 25% cheaper
  MatchGridParams submap_grid{0.05, 0.1f, 1.0f, 1.0};
  // Loop matches in two stages (Olson 2009's multi-resolution idea reduced to a coarse-then-fine
  // search on one grid): a wide search at 15 cm / 1.5 deg steps without refinement, then a narrow one
  // at 5 cm / 0.5 deg steps around its best with Gauss-Newton. ~10x fewer lookups than one fine search.
  ScanMatchParams loop_match{1.2, 0.349, 3, 0.0262, false, 20, 0.3, 0.3};    // +-1.2 m, +-20 deg
  ScanMatchParams loop_refine_match{0.15, 0.0524, 1, 0.00873, true, 20, 0.3, 0.3};  // +-0.15 m, +-3 deg
  double loop_search_radius_m = 4.0;   // a submap is a candidate when one of its nodes is this close
  int loop_every_nodes = 3;
  int loop_skip_recent_submaps = 2;    // the submaps still overlapping the local map are not candidates
  double loop_min_score = 0.65;        // 0.6 on Intel: 0.0957 m; 0.65: 0.0951 m (optimising every 20 closures)
  double loop_min_coarse_score = 0.3;  // the coarse stage must reach this to be refined
  double loop_sigma_xy_m = 0.05, loop_sigma_theta_rad = 0.02;
  int optimize_every_closures = 4;
  PoseGraphParams optimizer{15, 1.0, 1e-5};
  // The loop edge joins the submap's node nearest to the matched pose (its pose in the submap as it was
  // when the submap was built) instead of the submap's first node. A submap's first node carries its
  // own heading error, and in its frame that error moves a node a few metres away by the lever arm:
  // on the obstacle log (full SLAM, filter estimates good to 2.7 cm) loop edges from the first node were
  // off the truth by 2.4 cm median, 12.9 cm p90; from the nearest node by 1.9 cm, 9.6 cm. Graph SLAM keeps
  // the first node (its Intel figures were measured that way).
  bool link_nearest_node = false;
  // A match that slides: in a corridor the scan fits as well a little further along it, so the score
  // says nothing about that direction and the edge would pin an arbitrary position. The score must drop
  // by at least this (absolute, on [0, 1]) when the pose moves loop_slide_m either way in each of four
  // directions (0, 45, 90, 135 degrees), the mean of the two sides. 0: no check (graph SLAM).
  double loop_min_slide_drop = 0.0;
  double loop_slide_m = 0.1;
};

struct LoopCloserStats {
  int loop_attempts = 0, loop_closures = 0, optimizations = 0;
  int loop_slides_rejected = 0;  // matches that scored but slide (loop_min_slide_drop)
};

class LoopCloser {
 public:
  explicit LoopCloser(const LoopCloserParams& params = {});

  // A node at `estimate` with its matching end points in its own frame; returns its index.
  int add_node(const Pose2D& estimate, const std::vector<Point2f>& points);
  // An edge from the front end (consecutive nodes).
  void add_edge(const PoseGraphEdge& e) { graph_.add_edge(e); }
  // After the newest node and its edges were added: closes the current submap when it is full and,
  // on every loop_every_nodes-th node when `search` is set, tries loop closures from it. True when
  // the graph was optimised.
  bool process_newest(bool search = true);
  // Final optimisation: when closures are pending, or when the graph was never optimised. True when
  // it optimised.
  bool finish();

  // The end points of nodes [max(0, n - last_nodes), n) at their current estimates, appended to `out`
  // (cleared first).
  void recent_points(int last_nodes, std::vector<Point2f>* out) const;

  const PoseGraph& graph() const { return graph_; }
  const std::vector<Point2f>& points(int node) const { return points_[node]; }
  int num_submaps() const { return static_cast<int>(submaps_.size()); }
  const LoopCloserStats& stats() const { return stats_; }
  const LoopCloserParams& params() const { return params_; }

 private:
  struct Submap {
    int first = 0, last = 0;        // node range [first, last]
    MatchGrid grid;                 // in the frame of node `first`
    std::vector<Pose2D> poses;      // its nodes in that frame, as built
  };
  void close_submap_if_full();
  void try_loop_closures(int node);
  bool slides(const std::vector<Point2f>& points, const ScanMatchResult& m, const MatchGrid& grid) const;
  void optimize();

  LoopCloserParams params_;
  PoseGraph graph_;
  std::vector<std::vector<Point2f>> points_;  // per node, in its frame
  std::vector<Submap> submaps_;
  ScanMatcher loop_matcher_, loop_refiner_;
  std::vector<Point2f> scratch_;
  int submap_start_ = 0;
  int closures_since_opt_ = 0;
  LoopCloserStats stats_;
};

// `points` (in the frame of `pose`) moved into the frame `pose` is given in, appended to `out`.
void append_transformed(const std::vector<Point2f>& points, const Pose2D& pose, std::vector<Point2f>* out);

}  // namespace botlab
