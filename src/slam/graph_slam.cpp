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
      loop_.process_newest(params_.loop_closing);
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

OccupancyGrid GraphSlam::build_map() const {
  if (nodes_.empty()) return OccupancyGrid();
  double x0 = 1e18, x1 = -1e18, y0 = 1e18, y1 = -1e18;
  for (const auto& p : loop_.graph().nodes()) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  const double m = params_.mapping.max_range_m + 1.0, res = params_.map_meters_per_cell;
  GridGeometry g;
  g.meters_per_cell = res;
  g.origin_x = std::floor((x0 - m) / res) * res;
  g.origin_y = std::floor((y0 - m) / res) * res;
  g.width = static_cast<int>(std::ceil((x1 - x0 + 2 * m) / res)) + 1;
  g.height = static_cast<int>(std::ceil((y1 - y0 + 2 * m) / res)) + 1;
  OccupancyGrid grid(g);
  Mapper mapper(params_.mapping);
  for (std::size_t i = 0; i < nodes_.size(); ++i) mapper.update_rays(nodes_[i].rays, loop_.graph().nodes()[i], &grid);
  return grid;
}

}  // namespace botlab
