#include "slam/particle_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace botlab {

ParamSchema particle_filter_param_schema(ParticleFilterParams* p) {
  ParamSchema s;
  s.add_all("action", action_model_param_schema(&p->action));
  s.add_all("sensor", sensor_model_param_schema(&p->sensor));
  s.add("log_likelihood_scale", &p->log_likelihood_scale, "temper the scan log-likelihood by this factor",
        positive())
      .add("resample_ess_fraction", &p->resample_ess_fraction,
           "resample when the effective sample size falls below this share of the particles", between(0.0, 1.0));
  KldSamplingParams& k = p->kld;
  s.add("kld.enabled", &k.enabled,
        "localization: adapt the particle count to the cloud's spread by KLD sampling (slam_main: full SLAM and an "
        "explicit --num-particles keep a fixed count)")
      .add("kld.min_particles", &k.min_particles, "KLD sampling: fewest particles", between(1, 1e7))
      .add("kld.max_particles", &k.max_particles, "KLD sampling: most particles (time per scan grows with it)",
           between(1, 1e7))
      .add("kld.epsilon", &k.epsilon, "KLD sampling: bound on the KL divergence of the particles' histogram",
           positive())
      .add("kld.z", &k.z, "KLD sampling: upper standard-normal quantile of 1 - delta (2.326: delta = 0.01)",
           positive())
      .add("kld.bin_xy_m", &k.bin_xy_m, "KLD sampling: histogram bin size in x and y, m", positive())
      .add("kld.bin_theta_rad", &k.bin_theta_rad, "KLD sampling: histogram bin size in heading, rad", positive());
  return s;
}

int kld_sample_bound(int bins, double epsilon, double z) {
  if (bins <= 1) return 1;
  const double k1 = bins - 1.0;
  const double a = 2.0 / (9.0 * k1);
  const double c = 1.0 - a + std::sqrt(a) * z;
  const double n = k1 / (2.0 * epsilon) * c * c * c;
  // Clamped before the conversion: a huge histogram asks for more than an int holds.
  return static_cast<int>(std::ceil(std::min(n, static_cast<double>(std::numeric_limits<int>::max() / 2))));
}

void low_variance_resample(const std::vector<double>& weights, int count, double r, std::vector<int>* indices) {
  indices->clear();
  if (weights.empty() || count <= 0) return;
  indices->reserve(static_cast<std::size_t>(count));
  // PR table 4.4: one random offset r, then a comb u = r + m / M walked along the cumulative weights.
  const int last = static_cast<int>(weights.size()) - 1;
  const double step = 1.0 / count;
  double c = weights[0];
  int i = 0;
  for (int m = 0; m < count; ++m) {
    const double u = r + m * step;
    while (u > c && i < last) c += weights[++i];
    indices->push_back(i);
  }
}

ParticleFilter::ParticleFilter(const ParticleFilterParams& params)
    : params_(params), action_(params.action), sensor_(params.sensor), rng_(params.seed),
      motion_action_(params.action) {
  const KldSamplingParams& k = params_.kld;
  if (k.enabled && (k.min_particles < 1 || k.max_particles < k.min_particles))
    throw std::invalid_argument("KLD sampling needs 1 <= kld.min_particles <= kld.max_particles (got " +
                                std::to_string(k.min_particles) + ", " + std::to_string(k.max_particles) + ")");
  if (k.enabled && !(k.epsilon > 0 && k.z > 0 && k.bin_xy_m > 0 && k.bin_theta_rad > 0))
    throw std::invalid_argument("KLD sampling needs positive kld.epsilon, kld.z and bin sizes");
}

int ParticleFilter::kld_particle_count() {
  // Bins are keyed by their integer coordinates packed in 21 bits each, sorted and counted (in place:
  // nothing is allocated once the scratch has grown to the particle count).
  const KldSamplingParams& k = params_.kld;
  constexpr int64_t kBias = int64_t{1} << 20, kMask = (int64_t{1} << 21) - 1;
  bin_keys_.resize(particles_.size());
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Pose2D& p = particles_[i].pose;
    const int64_t bx = (static_cast<int64_t>(std::floor(p.x / k.bin_xy_m)) + kBias) & kMask;
    const int64_t by = (static_cast<int64_t>(std::floor(p.y / k.bin_xy_m)) + kBias) & kMask;
    const int64_t bt = (static_cast<int64_t>(std::floor((wrap_angle(p.theta) + kPi) / k.bin_theta_rad)) + kBias) & kMask;
    bin_keys_[i] = static_cast<uint64_t>((bx << 42) | (by << 21) | bt);
  }
  std::sort(bin_keys_.begin(), bin_keys_.end());
  const int bins = static_cast<int>(std::unique(bin_keys_.begin(), bin_keys_.end()) - bin_keys_.begin());
  quality_.kld_bins = bins;
  return std::clamp(kld_sample_bound(bins, k.epsilon, k.z), k.min_particles, k.max_particles);
}

void ParticleFilter::set_map(const OccupancyGrid& map) {
  sensor_.set_map(map);
  rebuild_free_cells(map);
}

bool ParticleFilter::update_map(const OccupancyGrid& map) {
  const bool changed = sensor_.update_map(map);
  // The free cells are needed only to draw random particles.
  if (changed && params_.inject) rebuild_free_cells(map);
  return changed;
}

void ParticleFilter::rebuild_free_cells(const OccupancyGrid& map) {
  free_geometry_ = map.geometry();
  free_cells_.clear();
  for (std::size_t i = 0; i < map.num_cells(); ++i)
    if (map.at_index(i) < 0) free_cells_.push_back(i);
}

void ParticleFilter::initialize_at(const Pose2D& pose) {
  const int n = std::max(1, params_.num_particles);
  std::normal_distribution<double> unit(0.0, 1.0);
  particles_.resize(n);
  for (Particle& p : particles_) {
    p.pose = {pose.x + params_.init_sigma_xy_m * unit(rng_), pose.y + params_.init_sigma_xy_m * unit(rng_),
              wrap_angle(pose.theta + params_.init_sigma_theta_rad * unit(rng_))};
    p.parent_pose = p.pose;
    p.weight = 1.0 / n;
  }
  log_w_.assign(n, 0.0);
  has_odom_ref_ = false;
  weighted_since_init_ = false;
  fit_initialized_ = false;
  estimate_ = pose;
  best_ = 0;
  quality_ = {};
}

bool ParticleFilter::initialize_global() {
  if (free_cells_.empty()) return false;
  const int n = std::max(params_.num_particles, params_.global_num_particles);
  particles_.resize(n);
  for (Particle& p : particles_) {
    p.pose = random_free_pose();
    p.parent_pose = p.pose;
    p.weight = 1.0 / n;
  }
  log_w_.assign(n, 0.0);
  has_odom_ref_ = false;
  weighted_since_init_ = false;
  fit_initialized_ = false;
  best_ = 0;
  estimate_ = particles_[0].pose;
  quality_ = {};
  return true;
}

Pose2D ParticleFilter::random_free_pose() {
  std::uniform_int_distribution<std::size_t> cell(0, free_cells_.size() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const CellIndex c = free_geometry_.cell_of_index(free_cells_[cell(rng_)]);
  const double res = free_geometry_.meters_per_cell;
  return {free_geometry_.origin_x + (c.x + unit(rng_)) * res, free_geometry_.origin_y + (c.y + unit(rng_)) * res,
          wrap_angle(unit(rng_) * 2.0 * kPi)};
}

Pose2D ParticleFilter::random_local_pose() {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double radius = params_.injection_local_radius_m;
  // Uniform in the disc; a few tries to land on a free cell (any cell when the map has no free ones).
  Pose2D p;
  for (int attempt = 0; attempt < 10; ++attempt) {
    const double r = radius * std::sqrt(unit(rng_)), a = unit(rng_) * 2.0 * kPi;
    p = {estimate_.x + r * std::cos(a), estimate_.y + r * std::sin(a), wrap_angle(unit(rng_) * 2.0 * kPi)};
    if (free_cells_.empty()) break;
    const CellIndex c = free_geometry_.world_to_cell(p.x, p.y);
    if (free_geometry_.contains(c) && sensor_.has_map() &&
        std::binary_search(free_cells_.begin(), free_cells_.end(), free_geometry_.index(c)))
      break;
  }
  return p;
}

bool ParticleFilter::predict(const Pose2D& odom_end, const Pose2D* motion_end) {
  const auto set_references = [&] {
    odom_ref_ = odom_end;
    has_odom_ref_ = true;
    has_motion_ref_ = motion_end != nullptr;
    if (motion_end) motion_ref_ = *motion_end;
  };
  if (!has_odom_ref_) {
    set_references();
    return false;
  }
  // PR table 8.2 line 4: x_t ~ p(x_t | u_t, x_{t-1}), u_t = the odometry pair.
  const bool moved = action_.set_motion(odom_ref_, odom_end);
  const bool other = motion_end && has_motion_ref_;
  const bool other_moved = other && motion_action_.set_motion(motion_ref_, *motion_end);
  // Motion below the thresholds keeps accumulating against the references.
  if (!moved && !other_moved) return false;
  const ActionModel& by = other ? motion_action_ : action_;
  for (Particle& p : particles_) {
    p.parent_pose = p.pose;
    p.pose = by.sample(p.pose, rng_);
  }
  set_references();
  return true;
}

void ParticleFilter::weight(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end) {
  const std::size_t n = particles_.size();
  quality_.updated = false;
  if (n == 0 || !sensor_.has_map() || !sensor_.map_has_obstacles()) return;
  sensor_.prepare_scan(scan, odom_start, odom_end);
  const int beams = sensor_.num_hit_beams();
  if (beams == 0) return;
  // Prior weights (normalised) for the augmented-MCL fit: the weighted mean likelihood of the scan.
  normalize();
  log_lik_.resize(n);
  double best_ll = -std::numeric_limits<double>::infinity();
  std::size_t best_ll_i = 0;
  for (std::size_t i = 0; i < n; ++i) {
    log_lik_[i] = sensor_.log_likelihood(particles_[i].pose);
    if (log_lik_[i] > best_ll) best_ll = log_lik_[i], best_ll_i = i;
  }
  // log sum_i w_i p(z | x_i), by log-sum-exp.
  double mx = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) mx = std::max(mx, std::log(std::max(weights_[i], 1e-300)) + log_lik_[i]);
  double acc = 0.0;
  for (std::size_t i = 0; i < n; ++i) acc += std::exp(std::log(std::max(weights_[i], 1e-300)) + log_lik_[i] - mx);
  const double fit = std::exp((mx + std::log(acc)) / beams);  // geometric mean per beam
  if (!fit_initialized_) {
    quality_.w_slow = quality_.w_fast = fit;
    fit_initialized_ = true;
  } else {
    quality_.w_slow += params_.alpha_slow * (fit - quality_.w_slow);
    quality_.w_fast += params_.alpha_fast * (fit - quality_.w_fast);
  }
  for (std::size_t i = 0; i < n; ++i) log_w_[i] += params_.log_likelihood_scale * log_lik_[i];
  normalize();
  double sum_sq = 0.0;
  for (double w : weights_) sum_sq += w * w;
  quality_.updated = true;
  quality_.num_beams = beams;
  quality_.best_log_likelihood_per_beam = log_lik_[best_ll_i] / beams;
  quality_.effective_sample_size = 1.0 / sum_sq;
  quality_.lost = quality_.best_log_likelihood_per_beam < params_.lost_log_likelihood_per_beam;
  weighted_since_init_ = true;
  compute_estimate();
}

void ParticleFilter::normalize() {
  const std::size_t n = particles_.size();
  const double mx = *std::max_element(log_w_.begin(), log_w_.end());
  weights_.resize(n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += (weights_[i] = std::exp(log_w_[i] - mx));
  best_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    weights_[i] /= sum;
    particles_[i].weight = weights_[i];
    if (weights_[i] > weights_[best_]) best_ = i;
  }
  // Keep the log weights bounded: shift so the best is 0.
  for (double& lw : log_w_) lw -= mx;
}

void ParticleFilter::compute_estimate() {
  const Pose2D& b = particles_[best_].pose;
  double sw = 0, sx = 0, sy = 0, sc = 0, ss = 0;
  for (const Particle& p : particles_) {
    if (distance(p.pose, b) > params_.estimate_radius_m ||
        std::fabs(angle_diff(p.pose.theta, b.theta)) > params_.estimate_angle_rad)
      continue;
    sw += p.weight;
    sx += p.weight * p.pose.x;
    sy += p.weight * p.pose.y;
    sc += p.weight * std::cos(p.pose.theta);
    ss += p.weight * std::sin(p.pose.theta);
  }
  estimate_ = sw > 0 ? Pose2D{sx / sw, sy / sw, std::atan2(ss, sc)} : b;
}

void ParticleFilter::resample_if_needed() {
  const std::size_t n = particles_.size();
  int target = std::max(1, params_.num_particles);
  quality_.resampled = false;
  quality_.injected = 0;
  quality_.kld_bins = 0;
  if (n == 0 || !quality_.updated) return;
  double inject_share = 0.0;
  if (params_.inject && !free_cells_.empty()) {
    if (quality_.w_slow > 0) inject_share = std::max(0.0, 1.0 - quality_.w_fast / quality_.w_slow);
    if (quality_.lost) inject_share = std::max(inject_share, params_.lost_injection_fraction);
    inject_share = std::min(inject_share, params_.max_injection_fraction);
  }
  const bool low_ess = quality_.effective_sample_size < params_.resample_ess_fraction * static_cast<double>(n);
  const KldSamplingParams& kld = params_.kld;
  if (kld.enabled) {
    // The count changes only at resamplings (a resampling each scan would cost the diversity that
    // resampling only when the ESS drops keeps), or when it left the bounds (a global start).
    const int count = static_cast<int>(n);
    const bool out_of_bounds = count < kld.min_particles || count > kld.max_particles;
    if (!low_ess && std::lround(inject_share * count) == 0 && !out_of_bounds) return;
    target = kld_particle_count();
  }
  const int injected = static_cast<int>(std::lround(inject_share * target));
  if (!low_ess && injected == 0 && static_cast<int>(n) == target) return;
  std::uniform_real_distribution<double> offset(0.0, 1.0 / std::max(1, target - injected));
  low_variance_resample(weights_, target - injected, offset(rng_), &indices_);
  scratch_.clear();
  scratch_.reserve(static_cast<std::size_t>(target));  // grows here, not inside the loops below
  std::normal_distribution<double> unit(0.0, 1.0);
  int unique = 0;
  for (std::size_t k = 0; k < indices_.size(); ++k) unique += (k == 0 || indices_[k] != indices_[k - 1]) ? 1 : 0;
  const bool roughen = unique < params_.roughen_below_unique_fraction * static_cast<double>(indices_.size());
  for (int idx : indices_) {
    Particle p = particles_[idx];
    if (roughen) {
      p.pose.x += params_.roughen_sigma_xy_m * unit(rng_);
      p.pose.y += params_.roughen_sigma_xy_m * unit(rng_);
      p.pose.theta = wrap_angle(p.pose.theta + params_.roughen_sigma_theta_rad * unit(rng_));
    }
    if (quality_.lost && params_.inject) {
      // Roughening while lost: lets a cloud stuck near a wrong pose climb the likelihood field.
      p.pose.x += params_.lost_jitter_xy_m * unit(rng_);
      p.pose.y += params_.lost_jitter_xy_m * unit(rng_);
      p.pose.theta = wrap_angle(p.pose.theta + params_.lost_jitter_theta_rad * unit(rng_));
    }
    scratch_.push_back(p);
  }
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  if (injected > 0) {
    // Mixture MCL (Thrun et al. 2001; PR 8.3.7): rather than keeping blind random poses, draw
    // several candidates per injected particle and keep them in proportion to how well they explain
    // the current scan (importance resampling by the tempered likelihood).
    const int per = std::max(1, params_.injection_candidates_per_particle);
    const int nc = injected * per;
    candidates_.resize(nc);
    cand_w_.resize(nc);
    double mx = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < nc; ++k) {
      candidates_[k] = unit01(rng_) < params_.injection_global_fraction ? random_free_pose() : random_local_pose();
      cand_w_[k] = per > 1 ? params_.log_likelihood_scale * sensor_.log_likelihood(candidates_[k]) : 0.0;
      mx = std::max(mx, cand_w_[k]);
    }
    double sum = 0.0;
    for (double& w : cand_w_) sum += (w = std::exp(w - mx));
    for (double& w : cand_w_) w /= sum;
    std::uniform_real_distribution<double> cand_offset(0.0, 1.0 / injected);
    low_variance_resample(cand_w_, injected, cand_offset(rng_), &cand_idx_);
    for (int idx : cand_idx_) {
      Particle p;
      p.pose = p.parent_pose = candidates_[idx];
      scratch_.push_back(p);
    }
  }
  // The best particle stays findable: its first copy in the new set.
  const auto copy = std::find(indices_.begin(), indices_.end(), static_cast<int>(best_));
  best_ = copy != indices_.end() ? static_cast<std::size_t>(copy - indices_.begin()) : 0;
  particles_.swap(scratch_);
  log_w_.assign(particles_.size(), 0.0);
  for (Particle& p : particles_) p.weight = 1.0 / static_cast<double>(particles_.size());
  weights_.assign(particles_.size(), 1.0 / static_cast<double>(particles_.size()));
  quality_.resampled = true;
  quality_.injected = injected;
}

Pose2D ParticleFilter::update(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end,
                              const Pose2D* motion_end) {
  if (particles_.empty()) initialize_at({});
  const bool first = !weighted_since_init_;
  const bool moved = predict(odom_end, motion_end);
  if (!moved && !first && params_.skip_update_when_stationary) {
    quality_.updated = false;
    quality_.resampled = false;
    quality_.injected = 0;
    return estimate_;
  }
  weight(scan, odom_start, odom_end);
  if (!quality_.updated) compute_estimate();  // no map yet (SLAM's first scan): the predicted cloud
  resample_if_needed();
  return estimate_;
}

void ParticleFilter::set_particle_pose(std::size_t i, const Pose2D& pose) {
  if (i < particles_.size()) particles_[i].pose = pose;
}

void ParticleFilter::transform_particles(const Pose2D& t) {
  for (Particle& p : particles_) {
    p.pose = compose(t, p.pose);
    p.parent_pose = compose(t, p.parent_pose);
  }
  estimate_ = compose(t, estimate_);
}

}  // namespace botlab
