#include "slam/filter_slam.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "common/angles.hpp"
#include "slam/scan_matcher.hpp"

namespace botlab {

namespace {
// Full SLAM keeps the fixed particle count and single-Gaussian motion noise its defaults were chosen with:
// KLD sampling and the wide motion samples are for localization on a fixed map (not evaluated on a map
// being built from the estimates).
ParticleFilterParams filter_params_for(const SlamParams& p) {
  ParticleFilterParams f = p.pf;
  f.kld.enabled = false;
  f.action.wide_fraction = 0.0;
  return f;
}

// The step matcher: graph SLAM's front end alone (its graph is never optimised).
GraphSlamParams step_matcher_params(const SlamParams& p) {
  GraphSlamParams g = p.graph;
  g.loop_closing = false;
  return g;
}
}  // namespace

FilterSlam::FilterSlam(const SlamParams& params)
    : params_(params),
      mapper_(mapping_params_for(params)),
      map_(initial_map(params)),
      filter_(filter_params_for(params)),
      loop_(params.slam_loop) {
  // The first pose defines the map frame: every particle starts exactly there.
  filter_.initialize_at(params_.initial_pose);
  for (std::size_t i = 0; i < filter_.particles().size(); ++i) filter_.set_particle_pose(i, params_.initial_pose);
  if (params_.slam_scan_steps) step_matcher_ = std::make_unique<GraphSlam>(step_matcher_params(params_));
}

EstimatorStep FilterSlam::add_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end) {
  const Pose2D* matched = step_matcher_ ? match_scan(scan, odom_start, odom_end) : nullptr;
  // The estimate replaces the end pose; the start pose keeps odometry's motion within the scan (the
  // moving laser scan), applied to the estimate.
  EstimatorStep step;
  bool map_it = false;
  step.estimate = localize(scan, odom_start, odom_end, matched, &map_it, &step.quality);
  const Pose2D start = compose(step.estimate, relative(odom_end, odom_start));
  corrected_ = false;
  if (map_it && has_returns(scan)) {
    step.mapping = map_scan(scan, start, step.estimate, odom_end);
    step.map_changed = true;
  }
  // A loop closure moved the map frame.
  step.pose = corrected_ ? compose(pending_correction_, step.estimate) : step.estimate;
  if (params_.slam_loop_closure) record_trajectory_node(step.pose);
  return step;
}

const Pose2D* FilterSlam::match_scan(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end) {
  step_matcher_->add_scan(scan, odom_start, odom_end);
  if (!step_matcher_->latest_end_pose(&matched_)) return nullptr;
  ++stats_.scan_steps;
  return &matched_;
}

void FilterSlam::record_trajectory_node(const Pose2D& pose) {
  const int node = static_cast<int>(loop_.graph().size()) - 1;
  traj_node_.push_back(node);
  traj_from_node_.push_back(node < 0 ? Pose2D{} : relative(loop_.graph().nodes()[node], pose));
}

Pose2D FilterSlam::before_first_map(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end,
                                    bool* map_it) {
  if (!has_returns(scan) || moved_before_map_) {
    // Scans without a return before the first map: nothing to map or weight, the pose follows odometry
    // (the filter's predicted cloud) and the first scan with returns is mapped where that left it.
    moved_before_map_ = true;
    *map_it = has_returns(scan);
    return filter_.update(scan, odom_start, odom_end);
  }
  // The first scan makes the map from the initial pose; its odometry is the filter's reference.
  filter_.predict(odom_end);
  *map_it = true;
  return params_.initial_pose;
}

Pose2D FilterSlam::localize(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end,
                            const Pose2D* matched, bool* map_it, const FilterQuality** quality) {
  *map_it = false;
  if (!have_mapped_) return before_first_map(scan, odom_start, odom_end, map_it);
  if (filter_map_stale_) {
    // Only the likelihood table near changed obstacle cells is recomputed (cheap per scan).
    if (filter_has_map_) filter_.update_map(map_); else filter_.set_map(map_);
    filter_has_map_ = true;
    filter_map_stale_ = false;
  }
  // Beams that end in unmapped space at the predicted pose are scored as no-returns (the scan is still
  // mapped whole), so they cannot pull the estimate toward poses that put them on walls already mapped
  // (slam_ignore_unmapped_beams).
  const LaserScan& scored = params_.slam_ignore_unmapped_beams ? gate_unmapped_beams(scan, odom_start, odom_end)
                                                               : scan;
  last_odom_end_ = odom_end;
  Pose2D est = filter_.update(scored, odom_start, odom_end, matched);
  if (params_.slam_ml_estimate) est = refine_estimate(est, odom_end);
  *quality = &filter_.quality();
  const Pose2D d = relative(last_mapped_pose_, est);
  *map_it = std::hypot(d.x, d.y) >= params_.slam_map_min_trans_m || std::fabs(d.theta) >= params_.slam_map_min_rot_rad;
  return est;
}

Pose2D FilterSlam::refine_estimate(const Pose2D& filter_estimate, const Pose2D& odom_end) {
  // The filter's estimate (the weighted mean near the best particle) is replaced by the most likely
  // pose of this scan on the map; a scan the filter did not weight keeps the last one, moved by the
  // odometry since (a stationary robot: the same pose; a scan without returns: the
  // pose follows odometry instead of freezing).
  Pose2D est = filter_estimate;
  // The prediction: the last estimate moved by odometry (the first: the filter's own).
  const Pose2D prediction = have_ml_estimate_ ? compose(ml_estimate_, relative(ml_odom_, odom_end)) : filter_estimate;
  if (filter_.quality().updated) est = most_likely_pose(est, prediction);
  else if (have_ml_estimate_) est = prediction;
  ml_estimate_ = est;
  ml_odom_ = odom_end;
  have_ml_estimate_ = true;
  return est;
}

Pose2D FilterSlam::most_likely_pose(const Pose2D& start, const Pose2D& prediction) {
  // Pattern search (coordinate ascent with halving steps) on the filter's own sensor model, on the scan
  // it has just weighted, untempered. The weighted mean of a tempered cloud is the posterior's mean,
  // which sits off the most likely pose wherever the likelihood is lopsided (a corridor's end, a
  // doorway). Full SLAM maps each scan at its estimate, so such an offset is added to the map scan after
  // scan; the most likely pose is not biased that way. A few dozen likelihood evaluations per scan.
  const SensorModel& sm = filter_.sensor_model();
  Pose2D p = start;
  double best = sm.log_likelihood(p);
  double step_xy = params_.slam_ml_step_xy_m, step_th = params_.slam_ml_step_theta_rad;
  for (int round = 0; round < params_.slam_ml_rounds; ++round) {
    for (int iter = 0; iter < params_.slam_ml_max_moves; ++iter) {
      bool moved = false;
      for (int k = 0; k < 6; ++k) {
        Pose2D q = p;
        const double sign = (k % 2 == 0) ? 1.0 : -1.0;
        if (k < 2) q.x += sign * step_xy;
        else if (k < 4) q.y += sign * step_xy;
        else q.theta = wrap_angle(q.theta + sign * step_th);
        const double l = sm.log_likelihood(q);
        if (l > best) best = l, p = q, moved = true;
      }
      if (!moved) break;
    }
    step_xy *= 0.5;
    step_th *= 0.5;
  }
  // Along the directions the scan does not fix, the climb is dropped and odometry's motion taken.
  Pose2D odometry_shift{};
  // (Only while the filter agrees with the prediction: a filter that moved off it, e.g. to another
  // mode of its cloud, is not overruled by odometry.)
  const bool near_prediction = distance(prediction, start) <= params_.slam_ml_max_shift_m;
  if (params_.slam_ml_min_information_ratio > 0.0 && near_prediction)
    p = drop_degenerate(start, p, prediction, &odometry_shift);
  // A climb that wandered off the cloud found another basin, not a refinement: keep the filter's.
  if (distance(p, start) > params_.slam_ml_max_shift_m ||
      std::fabs(angle_diff(p.theta, start.theta)) > params_.slam_ml_max_shift_rad) {
    ++stats_.ml_rejected;
    return start;
  }
  // The whole cloud moves by odometry's share, so it does not drift along the corridor either.
  if (odometry_shift.x != 0.0 || odometry_shift.y != 0.0) {
    filter_.transform_particles(odometry_shift);
    p.x += odometry_shift.x;
    p.y += odometry_shift.y;
  }
  filter_.set_particle_pose(filter_.best_index(), p);
  return p;
}

Pose2D FilterSlam::drop_degenerate(const Pose2D& start, const Pose2D& climbed, const Pose2D& prediction,
                                   Pose2D* odometry_shift) {
  // Where the scan does not fix the position (along a featureless corridor the likelihood is flat), the
  // climb slides wherever range noise tips it, scan after scan, and full SLAM maps every scan there. In
  // such a direction the estimate takes odometry's motion instead (solution remapping, Zhang et al. 2016,
  // "On degeneracy of optimization-based state estimation problems"). The directions are the
  // eigenvectors of the position information (minus the log-likelihood's Hessian, central differences
  // one sigma_hit apart at the filter's estimate); degenerate: information below
  // slam_ml_min_information_ratio of the largest.
  const SensorModel& sm = filter_.sensor_model();
  const double h = sm.params().sigma_hit_m;
  auto at = [&](double dx, double dy) { return sm.log_likelihood(Pose2D{start.x + dx, start.y + dy, start.theta}); };
  const double l0 = at(0, 0);
  Eigen::Matrix2d info;
  info(0, 0) = -(at(h, 0) - 2 * l0 + at(-h, 0)) / (h * h);
  info(1, 1) = -(at(0, h) - 2 * l0 + at(0, -h)) / (h * h);
  info(0, 1) = info(1, 0) = -(at(h, h) - at(h, -h) - at(-h, h) + at(-h, -h)) / (4 * h * h);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(info);
  const Eigen::Vector2d lambda = eig.eigenvalues();  // ascending
  *odometry_shift = Pose2D{};
  if (!(lambda(1) > 0.0)) return climbed;
  const Eigen::Vector2d climb(climbed.x - start.x, climbed.y - start.y);
  const Eigen::Vector2d odom(prediction.x - start.x, prediction.y - start.y);
  Eigen::Vector2d kept = Eigen::Vector2d::Zero(), shift = Eigen::Vector2d::Zero();
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d v = eig.eigenvectors().col(i);
    if (lambda(i) >= params_.slam_ml_min_information_ratio * lambda(1)) {
      kept += v * v.dot(climb);
    } else {
      shift += v * v.dot(odom);
      ++stats_.ml_degenerate;
    }
  }
  *odometry_shift = Pose2D{shift.x(), shift.y(), 0.0};
  return Pose2D{start.x + kept.x(), start.y + kept.y(), climbed.theta};
}

const LaserScan& FilterSlam::gate_unmapped_beams(const LaserScan& scan, const Pose2D& odom_start,
                                                 const Pose2D& odom_end) {
  gated_ = scan;
  if (!have_odom_end_) {
    have_odom_end_ = true;
    return gated_;
  }
  // The estimate this scan will most likely get: the last one moved by the odometry since.
  const Pose2D& last = have_ml_estimate_ ? ml_estimate_ : filter_.estimate();
  const Pose2D predicted = compose(last, relative(last_odom_end_, odom_end));
  build_moving_scan(scan, odom_start, odom_end, MovingScanParams{1}, &rays_);
  const GridGeometry& g = map_.geometry();
  const float max_range = static_cast<float>(params_.pf.sensor.max_range_m);
  const double c = std::cos(predicted.theta), sn = std::sin(predicted.theta);
  for (std::size_t i = 0; i < rays_.size() && i < gated_.size(); ++i) {
    const ScanRay& r = rays_[i];
    if (!r.hit() || r.range > max_range) continue;
    const double ex = r.origin_x + r.range * r.cos_dir, ey = r.origin_y + r.range * r.sin_dir;
    const CellIndex cell = g.world_to_cell(predicted.x + c * ex - sn * ey, predicted.y + sn * ex + c * ey);
    // Mapped: the end cell is known, or touches an occupied cell (a wall's unseen inside is unknown).
    bool mapped = g.contains(cell) && map_(cell.x, cell.y) != 0;
    for (int k = 0; k < 4 && !mapped; ++k) {
      const int nx = cell.x + (k == 0) - (k == 1), ny = cell.y + (k == 2) - (k == 3);
      mapped = g.contains(nx, ny) && map_(nx, ny) > 0;
    }
    if (!mapped) {
      gated_.ranges[i] = 0.0f;  // no return: the same constant for every particle
      ++stats_.beams_unmapped;
    }
  }
  return gated_;
}

MappingStats FilterSlam::map_scan(const LaserScan& scan, const Pose2D& start, const Pose2D& end,
                                  const Pose2D& odom_end) {
  const bool graph = params_.slam_loop_closure;
  // A growing map starts around the first mapped pose.
  if (params_.map_grows && !have_mapped_) map_ = start_map_around(end, params_);
  MappingStats ms;
  if (graph) {
    // The same as Mapper::update, with the rays kept for rebuilding the map at optimised poses.
    MovingScanParams mp;
    mp.beam_stride = params_.mapping.ray_stride;
    build_moving_scan(scan, start, end, mp, &map_rays_);
    ms = mapper_.update_rays(map_rays_, end, &map_);
  } else {
    ms = mapper_.update(scan, start, end, &map_);
  }
  filter_map_stale_ = true;
  last_mapped_pose_ = end;
  have_mapped_ = true;
  if (graph) add_to_graph(map_rays_, end, odom_end);
  return ms;
}

void FilterSlam::add_to_graph(const std::vector<ScanRay>& rays, const Pose2D& pose, const Pose2D& odom_end) {
  const int n = static_cast<int>(loop_.graph().size());
  bool new_node = n == 0;
  if (!new_node) {
    const Pose2D d = relative(last_node_odom_, odom_end);
    new_node = std::hypot(d.x, d.y) >= params_.slam_node_min_distance_m ||
               std::fabs(d.theta) >= params_.slam_node_min_angle_rad;
  }
  if (new_node) {
    scan_end_points(rays, static_cast<float>(params_.scan_import.min_range_m),
                    static_cast<float>(params_.pf.sensor.max_range_m), params_.slam_loop_beam_stride, &node_points_);
    new_node = n == 0 || node_points_.size() >= 10;  // too few returns to match: not a node
  }
  if (!new_node) {
    const int node = n - 1;
    mapped_scans_.push_back({rays, node, relative(loop_.graph().nodes()[node], pose)});
    return;
  }
  Pose2D z;
  Eigen::Matrix3d info = information_from_sigmas(params_.slam_loop_match_sigma_xy_m, params_.slam_loop_match_sigma_theta_rad);
  if (n > 0) {
    const Pose2D prev = loop_.graph().nodes()[n - 1];
    z = relative(prev, pose);
    if (params_.slam_loop_loosen_snaps) {
      const Pose2D d = relative(relative(last_node_odom_, odom_end), z);
      info = information_from_sigmas(std::max(params_.slam_loop_match_sigma_xy_m, std::hypot(d.x, d.y)),
                                     std::max(params_.slam_loop_match_sigma_theta_rad, std::fabs(d.theta)));
    }
  }
  loop_.add_node(pose, node_points_);
  if (n > 0) loop_.add_edge({n - 1, n, z, info, false});
  last_node_odom_ = odom_end;
  ++stats_.graph_nodes;
  mapped_scans_.push_back({rays, n, Pose2D{}});
  if (loop_.process_newest()) apply_optimization(pose);
  stats_.loop_attempts = loop_.stats().loop_attempts;
  stats_.loop_closures = loop_.stats().loop_closures;
  stats_.optimizations = loop_.stats().optimizations;
}

bool FilterSlam::apply_optimization(const Pose2D& newest_before) {
  // The newest node's correction, as a transform of the map frame: x_new = t (+) x_old.
  const Pose2D t = compose(loop_.graph().nodes().back(), inverse(newest_before));
  stats_.max_correction_m = std::max(stats_.max_correction_m, distance(loop_.graph().nodes().back(), newest_before));
  if (!params_.slam_loop_live_correction) return false;
  filter_.transform_particles(t);
  if (have_ml_estimate_) ml_estimate_ = compose(t, ml_estimate_);
  last_mapped_pose_ = compose(t, last_mapped_pose_);
  pending_correction_ = corrected_ ? compose(t, pending_correction_) : t;
  corrected_ = true;
  // The map again from every mapped scan at its node's optimised pose.
  // A growing map keeps its extent (and grows again if the optimised poses reach further).
  map_ = OccupancyGrid(params_.map_grows ? map_.geometry() : params_.map_geometry);
  const auto& nodes = loop_.graph().nodes();
  for (const MappedScan& m : mapped_scans_) mapper_.update_rays(m.rays, compose(nodes[m.node], m.from_node), &map_);
  filter_.set_map(map_);
  filter_has_map_ = true;
  filter_map_stale_ = false;
  return true;
}

bool FilterSlam::finish() {
  if (!params_.slam_loop_closure || loop_.stats().loop_closures == 0) return false;
  // The closures since the last optimisation are not wasted (and the final map is rebuilt).
  const Pose2D before = loop_.graph().nodes().back();
  corrected_ = false;
  const bool rebuilt = loop_.finish() && apply_optimization(before);
  stats_.optimizations = loop_.stats().optimizations;
  return rebuilt;
}

std::vector<TimedPose> FilterSlam::optimized_trajectory(const std::vector<TimedPose>& trajectory) const {
  std::vector<TimedPose> out;
  if (!params_.slam_loop_closure) return out;
  out.reserve(trajectory.size());
  const auto& nodes = loop_.graph().nodes();
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const int node = traj_node_[i];
    out.push_back({trajectory[i].utime, node < 0 ? trajectory[i].pose : compose(nodes[node], traj_from_node_[i])});
  }
  return out;
}

}  // namespace botlab
