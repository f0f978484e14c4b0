#include "slam/loop_closer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace botlab {

void append_transformed(const std::vector<Point2f>& points, const Pose2D& pose, std::vector<Point2f>* out) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (const auto& q : points)
    out->push_back({static_cast<float>(pose.x + c * q.x - s * q.y), static_cast<float>(pose.y + s * q.x + c * q.y)});
}

void validate(const LoopCloserParams& p) {
  const auto need = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("LoopCloserParams.") + field + " must be " + what);
  };
  need(p.submap_nodes >= 1, "submap_nodes", ">= 1");
  need(p.loop_every_nodes >= 1, "loop_every_nodes", ">= 1");
  need(p.loop_skip_recent_submaps >= 0, "loop_skip_recent_submaps", ">= 0");
  need(p.loop_search_radius_m > 0, "loop_search_radius_m", "> 0");
  need(p.loop_min_score >= 0 && p.loop_min_score <= 1, "loop_min_score", "in [0, 1]");
  need(p.loop_min_coarse_score >= 0 && p.loop_min_coarse_score <= 1, "loop_min_coarse_score", "in [0, 1]");
  need(p.loop_sigma_xy_m > 0, "loop_sigma_xy_m", "> 0");
  need(p.loop_sigma_theta_rad > 0, "loop_sigma_theta_rad", "> 0");
  need(p.optimize_every_closures >= 1, "optimize_every_closures", ">= 1");
  need(p.loop_min_slide_drop >= 0, "loop_min_slide_drop", ">= 0");
  need(p.loop_slide_m > 0, "loop_slide_m", "> 0");
  need(p.loop_group_min_nodes >= 1, "loop_group_min_nodes", ">= 1");
  need(p.loop_group_window_nodes >= 1, "loop_group_window_nodes", ">= 1");
  need(p.loop_group_ambiguity > 0, "loop_group_ambiguity", "> 0");
  need(p.loop_consistency_xy_m > 0, "loop_consistency_xy_m", "> 0");
  need(p.loop_consistency_xy_per_m >= 0, "loop_consistency_xy_per_m", ">= 0");
  need(p.loop_consistency_rad > 0, "loop_consistency_rad", "> 0");
  need(p.loop_consistency_rad_per_m >= 0, "loop_consistency_rad_per_m", ">= 0");
  need(p.loop_min_correction_m >= 0, "loop_min_correction_m", ">= 0");
  need(p.loop_min_correction_rad >= 0, "loop_min_correction_rad", ">= 0");
  need(p.loop_max_residual_sigmas >= 0, "loop_max_residual_sigmas", ">= 0");
}

LoopCloser::LoopCloser(const LoopCloserParams& params)
    : params_(params), loop_matcher_(params.loop_match), loop_refiner_(params.loop_refine_match) {
  validate(params_);
}

int LoopCloser::add_node(const Pose2D& estimate, const std::vector<Point2f>& points) {
  points_.push_back(points);
  path_.push_back(graph_.size() == 0 ? 0.0 : path_.back() + distance(graph_.nodes().back(), estimate));
  return graph_.add_node(estimate);
}

bool LoopCloser::process_newest() {
  const int node = static_cast<int>(graph_.size()) - 1;
  if (node < 0) return false;
  close_submap_if_full();
  if (node % std::max(1, params_.loop_every_nodes) != 0) return false;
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
  const std::vector<Pose2D> before = graph_.nodes();
  graph_.optimize(params_.optimizer);
  ++stats_.optimizations;
  closures_since_opt_ = 0;
  if (params_.loop_max_residual_sigmas <= 0) return;
  // Switchable constraints decided in one step: the worst loop edge beyond the gate is switched off and
  // the graph optimised again from where it was, so the wrong edge's pull leaves no trace.
  for (;;) {
    int worst = -1;
    double worst_r = params_.loop_max_residual_sigmas;
    const auto& edges = graph_.edges();
    for (std::size_t i = 0; i < edges.size(); ++i) {
      if (!edges[i].robust || !edges[i].enabled) continue;
      const Eigen::Vector3d e = graph_.edge_error(edges[i]);
      const double r = std::sqrt(e.dot(edges[i].information * e));
      if (r > worst_r) worst_r = r, worst = static_cast<int>(i);
    }
    if (worst < 0) return;
    graph_.set_edge_enabled(worst, false);
    ++stats_.loop_edges_switched_off;
    graph_.mutable_nodes() = before;
    graph_.optimize(params_.optimizer);
  }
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
    submit({from, node, z, information_from_sigmas(params_.loop_sigma_xy_m, params_.loop_sigma_theta_rad), true});
  }
  validate_pool();
}

void LoopCloser::add_candidate(const PoseGraphEdge& e) {
  if (e.from < 0 || e.to <= e.from || e.to >= static_cast<int>(graph_.size()))
    throw std::invalid_argument("LoopCloser::add_candidate: edge " + std::to_string(e.from) + " -> " +
                                std::to_string(e.to) + " is not from an older node to an existing one");
  submit(e);
  validate_pool();
}

void LoopCloser::submit(const PoseGraphEdge& e) {
  if (!agrees_with_chain(e)) {
    ++stats_.loop_chain_rejected;
    return;
  }
  Candidate c;
  c.edge = e;
  c.edge.robust = true;
  pool_.push_back(c);
  ++stats_.loop_candidates;
}

bool LoopCloser::within_drift(const Pose2D& d, double path_m) const {
  return std::hypot(d.x, d.y) <= params_.loop_consistency_xy_m + params_.loop_consistency_xy_per_m * path_m &&
         std::fabs(d.theta) <= params_.loop_consistency_rad + params_.loop_consistency_rad_per_m * path_m;
}

bool LoopCloser::agrees_with_chain(const PoseGraphEdge& e) const {
  const auto& x = graph_.nodes();
  return within_drift(relative(e.measurement, relative(x[e.from], x[e.to])), std::fabs(path_[e.to] - path_[e.from]));
}

bool LoopCloser::consistent(const PoseGraphEdge& a, const PoseGraphEdge& b) const {
  const auto& x = graph_.nodes();
  // The cycle fa -> ta (measured) -> tb (chain) -> fb (measured, inverted) against fa -> fb (chain).
  const Pose2D via_loops = compose(compose(a.measurement, relative(x[a.to], x[b.to])), inverse(b.measurement));
  const Pose2D d = relative(relative(x[a.from], x[b.from]), via_loops);
  return within_drift(d, std::fabs(path_[a.from] - path_[b.from]) + std::fabs(path_[a.to] - path_[b.to]));
}

std::vector<int> LoopCloser::clique(const std::vector<int>& members) const {
  const int n = static_cast<int>(members.size());
  std::vector<std::vector<char>> ok(n, std::vector<char>(n, 1));
  std::vector<int> degree(n, 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      ok[i][j] = ok[j][i] = consistent(pool_[members[i]].edge, pool_[members[j]].edge);
      if (ok[i][j]) ++degree[i], ++degree[j];
    }
  // Greedy: by falling degree (accepted entries first on ties), each joins when it agrees with all.
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (degree[a] != degree[b]) return degree[a] > degree[b];
    return pool_[members[a]].accepted && !pool_[members[b]].accepted;
  });
  std::vector<int> in;
  for (int i : order) {
    bool all = true;
    for (int j : in) all = all && ok[i][j];
    if (all) in.push_back(i);
  }
  std::vector<int> out;
  for (int i : in) out.push_back(members[i]);
  return out;
}

void LoopCloser::validate_pool() {
  const int newest = static_cast<int>(graph_.size()) - 1;
  std::vector<Candidate> kept;
  for (const auto& c : pool_) {
    if (newest - c.edge.to <= params_.loop_group_window_nodes) kept.push_back(c);
    else if (!c.accepted) ++stats_.loop_candidates_expired;
  }
  pool_.swap(kept);
  std::vector<int> all;
  bool pending = false;
  for (int i = 0; i < static_cast<int>(pool_.size()); ++i) {
    all.push_back(i);
    pending = pending || !pool_[i].accepted;
  }
  if (!pending) return;
  const std::vector<int> group = clique(all);
  std::vector<int> rest;
  for (int i : all) {
    bool agrees = false;  // a candidate that agrees with part of the group is no rival
    for (int j : group) agrees = agrees || (i == j) || consistent(pool_[i].edge, pool_[j].edge);
    if (!agrees) rest.push_back(i);
  }
  std::vector<int> nodes;
  for (int i : group) nodes.push_back(pool_[i].edge.to);
  std::sort(nodes.begin(), nodes.end());
  const int distinct = static_cast<int>(std::unique(nodes.begin(), nodes.end()) - nodes.begin());
  if (distinct < params_.loop_group_min_nodes) return;
  if (!rest.empty() && clique(rest).size() >= params_.loop_group_ambiguity * group.size()) {
    ++stats_.loop_ambiguous;
    return;
  }
  accept(group);
}

void LoopCloser::accept(const std::vector<int>& group) {
  std::vector<int> fresh;
  double dxy = 0, dth = 0;
  for (int i : group) {
    if (pool_[i].accepted) continue;
    fresh.push_back(i);
    const PoseGraphEdge& e = pool_[i].edge;
    const Pose2D d = relative(e.measurement, relative(graph_.nodes()[e.from], graph_.nodes()[e.to]));
    dxy += std::hypot(d.x, d.y);
    dth += std::fabs(d.theta);
  }
  if (fresh.empty()) return;
  const bool confirms_only = dxy / fresh.size() < params_.loop_min_correction_m &&
                             dth / fresh.size() < params_.loop_min_correction_rad;
  for (int i : fresh) {
    pool_[i].accepted = true;
    ++stats_.loop_closures;
    if (confirms_only) {
      ++stats_.loop_confirmed;
      continue;
    }
    graph_.add_edge(pool_[i].edge);
    ++closures_since_opt_;
  }
}

}  // namespace botlab
