#include "slam/graph_slam.hpp"

#include <algorithm>
#include <cmath>

namespace botlab {

GraphSlam::GraphSlam(const GraphSlamParams& params)
    : params_(params), loop_(params.loop), local_matcher_(params.local_match), local_wide_matcher_(params.local_wide_match),
      local_wide_refiner_(params.local_wide_refine) {}

bool GraphSlam::accepted(const ScanMatchResult& m, const Pose2D& guess) const {
  // "On the edge": within one search step of the window's border.
  const ScanMatchParams& w = params_.local_match;
  const double step_xy = w.xy_step_cells * params_.local_grid.meters_per_cell;
  const bool edge = std::fabs(m.pose.x - guess.x) >= w.window_xy_m - step_xy ||
                    std::fabs(m.pose.y - guess.y) >= w.window_xy_m - step_xy ||
                    std::fabs(wrap_angle(m.pose.theta - guess.theta)) >= w.window_theta_rad - w.theta_step_rad;
  return m.score >= params_.local_accept_score && !edge;
}

ScanMatchResult GraphSlam::match_local(const std::vector<Pose2D>& guesses) {
  const Pose2D& guess = guesses.front();
  ScanMatchResult best = local_matcher_.match(points_, guess, local_map_);
  last_match_fallback_ = false;
  if (params_.local_accept_score <= 0 || accepted(best, guess)) return best;
  last_match_fallback_ = true;
  // Score x the largest of the motion priors around the guesses.
  const auto posterior = [&](const ScanMatchResult& m) {
    double prior = 0;
    for (const Pose2D& g : guesses) prior = std::max(prior, local_wide_matcher_.prior_factor(m.pose, g));
    return m.score * prior;
  };
  double best_post = posterior(best);
  for (std::size_t k = 1; k < guesses.size(); ++k) {
    const ScanMatchResult v = local_matcher_.match(points_, guesses[k], local_map_);
    const double post = posterior(v);
    if (post > best_post) {
      best = v, best_post = post;
      ++stats_.velocity_wins;
      if (accepted(v, guesses[k])) return best;
    }
  }
  ++stats_.wide_searches;
  if (local_wide_map_stale_) {
    local_wide_map_ = MatchGrid::from_points(local_points_, params_.local_wide_grid);
    local_wide_map_stale_ = false;
  }
  const ScanMatchResult coarse = local_wide_matcher_.match(points_, guess, local_wide_map_);
  const ScanMatchResult wide = local_wide_refiner_.match(points_, coarse.pose, local_map_);
  if (posterior(wide) <= best_post) return best;
  ++stats_.wide_wins;
  return wide;
}

void GraphSlam::add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end) {
  ++stats_.scans;
  ScanRecord rec;
  rec.utime = scan.utime;
  rec.end_utime = scan.end_utime();
  rec.start_to_end = relative(odom_start, odom_end);
  const bool first = nodes_.empty();
  const Pose2D odom_since = first ? Pose2D{} : relative(nodes_.back().odom_end, odom_end);
  const bool moved = first || std::hypot(odom_since.x, odom_since.y) >= params_.node_min_distance_m ||
                     std::fabs(odom_since.theta) >= params_.node_min_angle_rad;
  if (moved) {
    build_moving_scan(scan, odom_start, odom_end, MovingScanParams{1}, &rays_);
    scan_end_points(rays_, params_.min_range_m, params_.max_range_m, params_.match_beam_stride, &points_);
    if (!first && points_.size() < 10) {
      // Too few returns to match: keep it as a plain odometry scan.
    } else {
      Pose2D estimate;
      if (!first) {
        const Pose2D guess = compose(loop_.graph().nodes().back(), odom_since);
        estimate = guess;
        // The other guesses: constant velocity (the last node step again, from the second node step
        // on).
        const int n = static_cast<int>(loop_.graph().nodes().size());
        const Pose2D& last = loop_.graph().nodes()[n - 1];
        guesses_.assign(1, guess);
        if (n >= 2) guesses_.push_back(compose(last, relative(loop_.graph().nodes()[n - 2], last)));
        const ScanMatchResult m = match_local(guesses_);
        if (m.score >= params_.local_min_score) {
          estimate = m.pose;
        } else {
          ++stats_.local_matches_rejected;
        }
        const int prev = static_cast<int>(nodes_.size()) - 1;
        const bool matched = m.score >= params_.local_min_score;
        add_node(estimate, odom_end);
        const Pose2D z = relative(loop_.graph().nodes()[prev], estimate);
        const Eigen::Matrix3d info =
            !matched               ? information_from_sigmas(params_.odom_sigma_xy_m, params_.odom_sigma_theta_rad)
            : last_match_fallback_ ? information_from_sigmas(params_.fallback_sigma_xy_m, params_.fallback_sigma_theta_rad)
                                   : information_from_sigmas(params_.match_sigma_xy_m, params_.match_sigma_theta_rad);
        loop_.add_edge({prev, prev + 1, matched ? z : odom_since, info, matched && last_match_fallback_});
      } else {
        add_node(estimate, odom_end);
      }
      const int node = static_cast<int>(nodes_.size()) - 1;
      if (params_.loop_closing) loop_.process_newest();  // (submaps are only for the loop search)
      sync_loop_stats();
      rebuild_local_map();
      rec.node = node;
      rec.from_node = relative(odom_end, odom_start);
      scans_.push_back(rec);
      return;
    }
  }
  rec.node = static_cast<int>(nodes_.size()) - 1;
  rec.from_node = rec.node >= 0 ? relative(nodes_.back().odom_end, odom_start) : Pose2D{};
  if (rec.node >= 0 && params_.match_every_scan && !local_map_.empty()) {
    // Between nodes the pose comes from a match against the local map too: wheel odometry turns badly.
    build_moving_scan(scan, odom_start, odom_end, MovingScanParams{1}, &rays_);
    scan_end_points(rays_, params_.min_range_m, params_.max_range_m, params_.match_beam_stride, &points_);
    const Pose2D& node_pose = loop_.graph().nodes()[rec.node];
    guesses_.assign(1, compose(node_pose, odom_since));
    const ScanMatchResult m = match_local(guesses_);
    if (m.score >= params_.local_min_score)
      rec.from_node = compose(relative(node_pose, m.pose), relative(odom_end, odom_start));
  }
  scans_.push_back(rec);
}

void GraphSlam::add_node(const Pose2D& estimate, const Pose2D& odom_end) {
  loop_.add_node(estimate, points_);
  Node n;
  n.rays = rays_;
  n.odom_end = odom_end;
  nodes_.push_back(std::move(n));
  ++stats_.nodes;
}

void GraphSlam::rebuild_local_map() {
  loop_.recent_points(params_.local_map_nodes, &local_points_);
  local_map_ = MatchGrid::from_points(local_points_, params_.local_grid);
  local_wide_map_stale_ = true;
}

void GraphSlam::finish() {
  loop_.finish();
  sync_loop_stats();
}

void GraphSlam::sync_loop_stats() {
  stats_.loop_attempts = loop_.stats().loop_attempts;
  stats_.loop_closures = loop_.stats().loop_closures;
  stats_.optimizations = loop_.stats().optimizations;
}

std::vector<TimedPose> GraphSlam::trajectory() const {
  std::vector<TimedPose> out;
  out.reserve(scans_.size());
  for (const auto& s : scans_) {
    if (s.node < 0) continue;
    out.push_back({s.utime, compose(loop_.graph().nodes()[s.node], s.from_node)});
  }
  return out;
}

std::vector<TimedPose> GraphSlam::end_trajectory() const {
  std::vector<TimedPose> out;
  out.reserve(scans_.size());
  for (const auto& s : scans_) {
    if (s.node < 0) continue;
    out.push_back({s.end_utime, end_pose(s)});
  }
  return out;
}

bool GraphSlam::latest_end_pose(Pose2D* pose) const {
  if (scans_.empty() || scans_.back().node < 0) return false;
  *pose = end_pose(scans_.back());
  return true;
}

Pose2D GraphSlam::end_pose(const ScanRecord& s) const {
  return compose(compose(loop_.graph().nodes()[s.node], s.from_node), s.start_to_end);
}

ParamSchema graph_slam_param_schema(GraphSlamParams* p) {
  ParamSchema s;
  s.add("node_min_distance_m", &p->node_min_distance_m, "a new node after this much odometry motion, m",
        non_negative())
      .add("node_min_angle_rad", &p->node_min_angle_rad, "... or this much rotation, rad", non_negative())
      .add("beam_stride", &p->match_beam_stride, "matching points: every n-th beam", between(1, 1000))
      .add("min_range_m", &p->min_range_m, "matching points: beams from this range, m", non_negative())
      .add("max_range_m", &p->max_range_m, "matching points: beams up to this range, m", positive())
      .add("local_map_nodes", &p->local_map_nodes, "nodes in the rolling local map", between(1, 100000))
      .add("local_window_m", &p->local_match.window_xy_m, "narrow local match window, +- m", positive())
      .add("local_window_rad", &p->local_match.window_theta_rad, "narrow local match window, +- rad", positive())
      .add("local_accept_score", &p->local_accept_score,
           "narrow matches scoring below this also try the fallbacks (0: never)", between(0.0, 1.0))
      .add("local_min_score", &p->local_min_score, "below: odometry is used instead of the match",
           between(0.0, 1.0))
      .add("wide_window_m", &p->local_wide_match.window_xy_m, "wide fallback window, +- m", positive())
      .add("wide_window_rad", &p->local_wide_match.window_theta_rad, "wide fallback window, +- rad", positive())
      .add("prior_sigma_m", &p->local_wide_match.prior_sigma_xy_m, "fallback motion prior, m (0: none)",
           non_negative())
      .add("prior_sigma_rad", &p->local_wide_match.prior_sigma_theta_rad, "fallback motion prior, rad (0: none)",
           non_negative())
      .add("match_every_scan", &p->match_every_scan, "scans between nodes are matched too (else odometry)")
      .add("edge_sigma_m", &p->match_sigma_xy_m, "consecutive-edge standard deviation, m", positive())
      .add("edge_sigma_rad", &p->match_sigma_theta_rad, "consecutive-edge standard deviation, rad", positive())
      .add("fallback_sigma_m", &p->fallback_sigma_xy_m, "fallback-edge standard deviation, m", positive())
      .add("fallback_sigma_rad", &p->fallback_sigma_theta_rad, "fallback-edge standard deviation, rad", positive())
      .add("odom_sigma_m", &p->odom_sigma_xy_m, "odometry-edge standard deviation, m", positive())
      .add("odom_sigma_rad", &p->odom_sigma_theta_rad, "odometry-edge standard deviation, rad", positive())
      .add("loop_closing", &p->loop_closing, "search loop closures against old submaps")
      .add("loop.submap_nodes", &p->loop.submap_nodes, "nodes per submap", between(1, 100000))
      .add("loop.search_radius_m", &p->loop.loop_search_radius_m, "submaps this close are candidates, m",
           positive())
      .add("loop.every_nodes", &p->loop.loop_every_nodes, "search from every n-th node", between(1, 100000))
      .add("loop.min_score", &p->loop.loop_min_score, "loop matches are accepted above this score",
           between(0.0, 1.0))
      .add("loop.window_m", &p->loop.loop_match.window_xy_m, "loop search window, +- m", positive())
      .add("loop.window_rad", &p->loop.loop_match.window_theta_rad, "loop search window, +- rad", positive())
      .add("loop.sigma_m", &p->loop.loop_sigma_xy_m, "loop-edge standard deviation, m", positive())
      .add("loop.sigma_rad", &p->loop.loop_sigma_theta_rad, "loop-edge standard deviation, rad", positive())
      .add("loop.optimize_every_closures", &p->loop.optimize_every_closures, "optimise after this many closures",
           between(1, 100000))
      .add("loop.huber_sigmas", &p->loop.optimizer.huber_delta, "Huber kernel width of loop edges, sigmas",
           positive());
  return s;
}

}  // namespace botlab
