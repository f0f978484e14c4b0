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
//    a refined match scoring at least loop_min_score becomes a candidate;
//  - validates candidates before they enter the graph (Olson 2009, "Recognizing places using spectrally
//    clustered local matches": pairwise consistency): candidates wait in a pool until several of them,
//    from different nodes, agree with each other through the front-end chain between their nodes; a
//    group with a rival group of look-alike closures that disagrees with it is held (ambiguous); an
//    accepted group becomes Huber-weighted edges, or only confirms the estimate when it corrects it by
//    less than the edges' own noise;
//  - after an optimisation, switches off the loop edge whose residual stays far beyond its sigma and
//    optimises again from the poses before (Suenderhauf and Protzel's switchable constraints, decided
//    in one step);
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
  int submap_nodes = 40;               // larger submaps: fewer, cheaper loop searches, same accuracy on buildings
  MatchGridParams submap_grid{.meters_per_cell = 0.05, .sigma_m = 0.1f, .max_distance_m = 1.0f, .margin_m = 1.0};
  // Loop matches in two stages (Olson 2009's multi-resolution idea reduced to a coarse-then-fine
  // search on one grid): a wide search at 15 cm / 1.5 deg steps without refinement, then a narrow one
  // at 5 cm / 0.5 deg steps around its best with Gauss-Newton: far fewer lookups than one fine search.
  ScanMatchParams loop_match{.window_xy_m = 1.2, .window_theta_rad = 0.349, .xy_step_cells = 3,  // +-20 deg
                             .theta_step_rad = 0.0262, .refine = false, .refine_iterations = 20,
                             .refine_max_distance_m = 0.3, .refine_max_shift_m = 0.3};
  ScanMatchParams loop_refine_match{.window_xy_m = 0.15, .window_theta_rad = 0.0524, .xy_step_cells = 1,  // +-3 deg
                                    .theta_step_rad = 0.00873, .refine = true, .refine_iterations = 20,
                                    .refine_max_distance_m = 0.3, .refine_max_shift_m = 0.3};
  double loop_search_radius_m = 4.0;   // a submap is a candidate when one of its nodes is this close
  int loop_every_nodes = 3;
  int loop_skip_recent_submaps = 2;    // the submaps still overlapping the local map are not candidates
  double loop_min_score = 0.65;        // the refined match's score, on [0, 1]
  double loop_min_coarse_score = 0.3;  // the coarse stage must reach this to be refined
  double loop_sigma_xy_m = 0.05, loop_sigma_theta_rad = 0.02;
  int optimize_every_closures = 4;
  PoseGraphParams optimizer{.max_iterations = 15, .huber_delta = 1.0, .stop_step = 1e-5};
  // The loop edge joins the submap's node nearest to the matched pose (its pose in the submap as it was
  // when the submap was built) instead of the submap's first node. A submap's first node carries its
  // own heading error, and in its frame that error moves a node a few metres away by the lever arm.
  // Graph SLAM keeps the first node.
  bool link_nearest_node = false;
  // A match that slides: in a corridor the scan fits as well a little further along it, so the score
  // says nothing about that direction and the edge would pin an arbitrary position. The score must drop
  // by at least this (absolute, on [0, 1]) when the pose moves loop_slide_m either way in each of four
  // directions (0, 45, 90, 135 degrees), the mean of the two sides. 0: no check (graph SLAM).
  double loop_min_slide_drop = 0.0;
  double loop_slide_m = 0.1;

  // Candidate validation (pairwise consistency). A candidate first has to agree with the front-end
  // chain: its correction of the current estimate, relative(z, chain(from -> to)), within the
  // tolerance below for L the path length from `from` to `to` (a correction larger than the chain can
  // have drifted is a look-alike place). Two candidates a (submap node fa -> node ta, measured
  // z_a) and b agree when the cycle z_a (+) chain(ta -> tb) (+) z_b^-1 returns to chain(fa -> fb) within
  // loop_consistency_xy_m + loop_consistency_xy_per_m * L in translation and loop_consistency_rad +
  // loop_consistency_rad_per_m * L in heading, L the path length of the two chain pieces (the front
  // end's drift grows with the distance driven). A group is a set of mutually agreeing candidates (and
  // the accepted closures still in the pool) from at least loop_group_min_nodes different nodes; it is
  // accepted unless a rival group, disagreeing with it, has at least loop_group_ambiguity times its
  // size (two look-alike places: neither is trusted). Candidates leave the pool when their node is
  // loop_group_window_nodes older than the newest. loop_group_min_nodes 1: every candidate is accepted
  // at once (no validation).
  int loop_group_min_nodes = 3;
  int loop_group_window_nodes = 30;
  double loop_group_ambiguity = 0.5;
  double loop_consistency_xy_m = 0.15, loop_consistency_xy_per_m = 0.03;
  double loop_consistency_rad = 0.05, loop_consistency_rad_per_m = 0.01;
  // An accepted group whose mean correction of the current estimate (the measured pose of the node in
  // the submap node's frame against the estimated one) is below both of these only confirms the
  // estimate and adds no edge: an edge that says what the chain already says adds only its own noise.
  // 0: every accepted closure is an edge.
  double loop_min_correction_m = 0.05, loop_min_correction_rad = 0.035;
  // After an optimisation, a loop edge whose residual sqrt(e' Omega e) exceeds this (in its standard
  // deviations) is switched off and the graph optimised again from the poses before, the worst edge
  // first, until none is left (a wrong closure the group test let through). 0: never.
  double loop_max_residual_sigmas = 0.0;
};

// Throws std::invalid_argument naming the first field out of its range.
void validate(const LoopCloserParams& p);

struct LoopCloserStats {
  int loop_attempts = 0, optimizations = 0;
  int loop_closures = 0;          // accepted closures: edges, and those that only confirmed (loop_confirmed)
  int loop_slides_rejected = 0;  // matches that scored but slide (loop_min_slide_drop)
  int loop_candidates = 0;        // matches that scored and did not slide: entered the validation pool
  int loop_chain_rejected = 0;   // matches whose correction is more than the chain can have drifted
  int loop_candidates_expired = 0;  // left the pool without joining an accepted group
  int loop_ambiguous = 0;         // group tests held back by a rival group
  int loop_confirmed = 0;         // accepted closures that only confirmed the estimate (no edge)
  int loop_edges_switched_off = 0;  // loop edges switched off by their residual after optimisation
};

class LoopCloser {
 public:
  explicit LoopCloser(const LoopCloserParams& params = {});

  // A node at `estimate` with its matching end points in its own frame; returns its index.
  int add_node(const Pose2D& estimate, const std::vector<Point2f>& points);
  // An edge from the front end (consecutive nodes).
  void add_edge(const PoseGraphEdge& e) { graph_.add_edge(e); }
  // After the newest node and its edges were added: closes the current submap when it is full and,
  // on every loop_every_nodes-th node, tries loop closures from it. True when the graph was optimised.
  bool process_newest();
  // A loop-closure candidate from elsewhere (a place recogniser, a test): `e.from` older than `e.to`,
  // both existing nodes, its measurement the pose of `to` in `from`'s frame. It goes through the same
  // validation as the loop closer's own matches (robust edge once accepted; optimised at finish()).
  // Throws std::invalid_argument for an edge that is not between existing nodes, older to newer.
  void add_candidate(const PoseGraphEdge& e);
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
  // A validation-pool entry: a candidate edge, and whether it is already accepted.
  struct Candidate {
    PoseGraphEdge edge;
    bool accepted = false;
  };
  void submit(const PoseGraphEdge& e);
  bool within_drift(const Pose2D& cycle_error, double path_m) const;
  bool agrees_with_chain(const PoseGraphEdge& e) const;
  bool consistent(const PoseGraphEdge& a, const PoseGraphEdge& b) const;
  // The largest greedy clique of mutually consistent entries among `members` (indices into pool_).
  std::vector<int> clique(const std::vector<int>& members) const;
  void validate_pool();
  void accept(const std::vector<int>& group);
  bool slides(const std::vector<Point2f>& points, const ScanMatchResult& m, const MatchGrid& grid) const;
  void optimize();

  LoopCloserParams params_;
  PoseGraph graph_;
  std::vector<std::vector<Point2f>> points_;  // per node, in its frame
  std::vector<Submap> submaps_;
  std::vector<double> path_;                  // per node: path length from node 0 at its first estimate
  std::vector<Candidate> pool_;
  ScanMatcher loop_matcher_, loop_refiner_;
  std::vector<Point2f> scratch_;
  int submap_start_ = 0;
  int closures_since_opt_ = 0;
  LoopCloserStats stats_;
};

// `points` (in the frame of `pose`) moved into the frame `pose` is given in, appended to `out`.
void append_transformed(const std::vector<Point2f>& points, const Pose2D& pose, std::vector<Point2f>* out);

}  // namespace botlab
