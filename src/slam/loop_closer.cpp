#include "slam/loop_closer.hpp"

#include <algorithm>
#include <cmath>

namespace botlab {

void append_transformed(const std::vector<Point2f>& points, const Pose2D& pose, std::vector<Point2f>* out) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (const auto& q : points)
    out->push_back({static_cast<float>(pose.x + c * q.x - s * q.y), static_cast<float>(pose.y + s * q.x + c * q.y)});
}

LoopCloser::LoopCloser(const LoopCloserParams& params)
    : params_(params), loop_matcher_(params.loop_match), loop_refiner_(params.loop_refine_match) {}

int LoopCloser::add_node(const Pose2D& estimate, const std::vector<Point2f>& points) {
  points_.push_back(points);
  return graph_.add_node(estimate);
}

bool LoopCloser::process_newest(bool search) {
  const int node = static_cast<int>(graph_.size()) - 1;
  if (node < 0) return false;
  close_submap_if_full();
  if (!search || node % std::max(1, params_.loop_every_nodes) != 0) return false;
  try_loop_closures(node);
  if (closures_since_opt_ < params_.optimize_every_closures) return false;
  optimize();
  return true;
}

bool LoopCloser::finish() {
  if (closures_since_opt_ == 0 && stats_.optimizations > 0) return false;
  optimize();
  return true;
}

void LoopCloser::optimize() {
  graph_.optimize(params_.optimizer);
  ++stats_.optimizations;
  closures_since_opt_ = 0;
}

void LoopCloser::recent_points(int last_nodes, std::vector<Point2f>* out) const {
  out->clear();
  const int n = static_cast<int>(graph_.size());
  for (int i = std::max(0, n - last_nodes); i < n; ++i) append_transformed(points_[i], graph_.nodes()[i], out);
}

void LoopCloser::close_submap_if_full() {
  const int n = static_cast<int>(graph_.size());
  if (n - submap_start_ < params_.submap_nodes) return;
  Submap sm;
  sm.first = submap_start_;
  sm.last = n - 1;
  const Pose2D anchor = graph_.nodes()[sm.first];
  scratch_.clear();
  for (int i = sm.first; i <= sm.last; ++i) {
    sm.poses.push_back(relative(anchor, graph_.nodes()[i]));
    append_transformed(points_[i], sm.poses.back(), &scratch_);
  }
  sm.grid = MatchGrid::from_points(scratch_, params_.submap_grid);
  submaps_.push_back(std::move(sm));
  submap_start_ = n;
}

bool LoopCloser::slides(const std::vector<Point2f>& points, const ScanMatchResult& m, const MatchGrid& grid) const {
  const double d = params_.loop_slide_m;
  for (int k = 0; k < 4; ++k) {
    const double a = k * M_PI / 4, dx = d * std::cos(a), dy = d * std::sin(a);
    const double s1 = ScanMatcher::score_at(points, {m.pose.x + dx, m.pose.y + dy, m.pose.theta}, grid);
    const double s2 = ScanMatcher::score_at(points, {m.pose.x - dx, m.pose.y - dy, m.pose.theta}, grid);
    if (m.score - 0.5 * (s1 + s2) < params_.loop_min_slide_drop) return true;
  }
  return false;
}

void LoopCloser::try_loop_closures(int node) {
  const Pose2D x = graph_.nodes()[node];
  const int candidates = static_cast<int>(submaps_.size()) - params_.loop_skip_recent_submaps;
  const double r2 = params_.loop_search_radius_m * params_.loop_search_radius_m;
  for (int s = 0; s < candidates; ++s) {
    const Submap& sm = submaps_[s];
    bool near = false;
    for (int i = sm.first; i <= sm.last && !near; ++i) {
      const Pose2D& p = graph_.nodes()[i];
      near = (p.x - x.x) * (p.x - x.x) + (p.y - x.y) * (p.y - x.y) <= r2;
    }
    if (!near) continue;
    ++stats_.loop_attempts;
    const Pose2D anchor = graph_.nodes()[sm.first];
    const ScanMatchResult coarse = loop_matcher_.match(points_[node], relative(anchor, x), sm.grid);
    if (coarse.score < params_.loop_min_coarse_score) continue;
    const ScanMatchResult m = loop_refiner_.match(points_[node], coarse.pose, sm.grid);
    if (m.score < params_.loop_min_score) continue;
    if (params_.loop_min_slide_drop > 0 && slides(points_[node], m, sm.grid)) {
      ++stats_.loop_slides_rejected;
      continue;
    }
    int from = sm.first;
    Pose2D z = m.pose;
    if (params_.link_nearest_node) {
      double best = 1e300;
      for (int i = sm.first; i <= sm.last; ++i) {
        const double d = distance(sm.poses[i - sm.first], m.pose);
        if (d < best) best = d, from = i;
      }
      z = relative(sm.poses[from - sm.first], m.pose);
    }
    graph_.add_edge({from, node, z, information_from_sigmas(params_.loop_sigma_xy_m, params_.loop_sigma_theta_rad), true});
    ++stats_.loop_closures;
    ++closures_since_opt_;
  }
}

}  // namespace botlab
