#pragma once
// Monte Carlo localization (Probabilistic Robotics 8.3, table 8.2) with the odometry motion model
// (slam/action_model.hpp) and the likelihood-field sensor model (slam/sensor_model.hpp), low-variance
// resampling (PR table 4.4) when the effective sample size drops, and optional random-particle
// injection (augmented MCL, PR 8.3.5, table 8.3) so a kidnapped or badly initialised robot recovers.
//
// A plain library: the caller gives odometry poses, scans and maps; the filter returns the estimate and
// the particles. One filter serves localization on a fixed map (set_map once) and SLAM (update_map after
// every map update: only the part of the likelihood table near changed cells is recomputed).
//
// Per scan (update):
//   1. predict: every particle moves by a noisy copy of the odometry motion since the last update,
//      from the odometry at the previous update to the odometry at this scan's END time;
//   2. weight: log w += log_likelihood_scale * sum_k log p(z_k | x, m), beams from the moving laser scan;
//      normalised by log-sum-exp;
//   3. estimate: the weighted mean of the particles near the best one (headings averaged on the circle);
//   4. resample (low variance) when ESS < resample_ess_fraction * N, to the count KLD sampling asks for
//      (kld.enabled; else num_particles), with a small roughening jitter,
//      and (inject = true) replace a share of the particles by random ones when the measurement fit
//      dropped (w_fast / w_slow) or is poor; random particles are drawn as several candidates each,
//      importance-resampled by the current scan (mixture MCL), so a lost robot recovers in a few scans.
#include <cstdint>
#include <random>
#include <vector>

#include "common/param_schema.hpp"
#include "common/laser_scan.hpp"
#include "common/pose.hpp"
#include "slam/action_model.hpp"
#include "slam/occupancy_grid.hpp"
#include "slam/sensor_model.hpp"

namespace botlab {

struct Particle {
  Pose2D pose;         // the robot at the end of the last scan
  Pose2D parent_pose;  // this particle's pose before the last prediction (particle_t.parent_pose)
  double weight = 0.0; // normalised: the weights of all particles sum to 1
};

// KLD sampling (Fox 2003; Probabilistic Robotics 8.3.7, table 8.4): the particle count follows the spread of
// the cloud. At each resampling the predicted particles (moved by this step's odometry, before weighting:
// samples of the predictive belief, as table 8.4 bins them) are counted in bins of bin_xy_m x bin_xy_m x
// bin_theta_rad; with k bins occupied the new count is the number of samples that keeps the KL divergence
// between their histogram and the belief below epsilon with probability 1 - delta (z = the upper 1 - delta
// quantile of the standard normal), within [min_particles, max_particles]. Large or noisy steps spread the
// prediction over more bins and get more particles; a cloud that concentrated gets fewer.
struct KldSamplingParams {
  bool enabled = true;
  // Bounds: min_particles keeps a tracking cloud dense enough for its accuracy on small steps; max_particles
  // bounds the time per scan (linear in the count).
  int min_particles = 500;
  int max_particles = 5000;
  double epsilon = 0.01;   // KL divergence bound (AMCL's kld_err)
  double z = 2.326;        // upper quantile of N(0, 1) for delta = 0.01 (Fox 2003)
  // Bins as AMCL's (0.5 m, 10 degrees): coarser than the tracking error, so the count measures the
  // spread of the prediction, not the sensor's resolution.
  double bin_xy_m = 0.5;
  double bin_theta_rad = 0.1745;
};

// Fox 2003, eq. (8) (PR table 8.4): samples needed for k occupied bins,
// (k - 1) / (2 epsilon) * (1 - 2 / (9 (k - 1)) + sqrt(2 / (9 (k - 1))) z)^3; 1 for k <= 1.
int kld_sample_bound(int bins, double epsilon, double z);

struct ParticleFilterParams {
  // The count at initialize_at(), and at every step when kld.enabled is false.
  int num_particles = 1000;
  uint32_t seed = 1;
  ActionModelParams action;
  SensorModelParams sensor;
  KldSamplingParams kld;
  // Beams of one scan are not independent (map errors are shared by neighbouring beams, PR 6.3.4):
  // the summed log-likelihood is tempered by this factor so that a 300-beam scan does not collapse the
  // cloud onto one particle. 1 = the book's plain product.
  double log_likelihood_scale = 0.2;
  // Resample when the effective sample size 1 / sum w^2 falls below this share of the particle count.
  double resample_ess_fraction = 0.5;
  // initialize_at(): Gaussian spread around the given pose.
  double init_sigma_xy_m = 0.05;
  double init_sigma_theta_rad = 0.05;
  // initialize_global(): particles drawn uniformly over the free cells; the first resampling brings the
  // count back to num_particles.
  int global_num_particles = 20000;
  // The estimate averages the particles within this distance and heading of the best particle.
  double estimate_radius_m = 0.15;
  double estimate_angle_rad = 0.2;
  // When the odometry has not moved since the last update, skip the scan (repeating the same
  // measurement at the same place would only over-count it and deplete the cloud).
  bool skip_update_when_stationary = true;

  // Augmented MCL (PR 8.3.5). The measurement fit is the weighted mean likelihood per beam
  // (geometric mean over the scan's beams, so it is comparable between scans); w_slow and w_fast
  // are its slow and fast averages and a share max(0, 1 - w_fast / w_slow) of the particles is
  // replaced by random ones at resampling.
  bool inject = false;
  double alpha_slow = 0.02;
  double alpha_fast = 0.3;
  // The fit can also be poor from the start (a wrong initial guess never "drops"): when the best
  // particle's mean log p per beam is below this, at least lost_injection_fraction is injected and
  // resampled particles are jittered so the cloud can climb to the right pose. With the default
  // sensor model a tracking filter scores ~1.9 in simulation and 1.7-1.9 on the real Mbot log; a
  // pose 1 m off scores below 0.5.
  double lost_log_likelihood_per_beam = 1.0;
  double lost_injection_fraction = 0.1;
  double lost_jitter_xy_m = 0.03;
  double lost_jitter_theta_rad = 0.03;
  double max_injection_fraction = 0.3;
  // Roughening (Gordon et al. 1993): when a resampling draws its particles from fewer than this share
  // of distinct parents (1 = at every resampling), the copies are jittered. The odometry model spreads
  // particles almost only along the direction of travel; without this a cloud that collapsed a few cm
  // to the side of the truth (e.g. after an injected particle won) has no spread to get back. The jitter
  // is kept well below the tracking error it prevents.
  double roughen_below_unique_fraction = 1.0;
  double roughen_sigma_xy_m = 0.005;
  double roughen_sigma_theta_rad = 0.005;
  // Injected particles: this share uniformly over the free cells of the map, the rest uniformly within
  // injection_local_radius_m of the estimate (any heading; where a lost robot most likely is).
  double injection_global_fraction = 0.5;
  double injection_local_radius_m = 1.5;
  // Candidates drawn per injected particle, scored on the current scan and importance-resampled
  // (mixture MCL, Thrun et al. 2001): 1 = the book's blind random particles; more candidates cost one scan
  // scoring each, and only while the robot is lost.
  int injection_candidates_per_particle = 20;
};
// The filter's tuning by name ("action.*", "sensor.*", "kld.*"); particle count, seed and injection stay flags.
ParamSchema particle_filter_param_schema(ParticleFilterParams* p);

// What a user looks at to tell whether localization is working.
struct FilterQuality {
  bool updated = false;                    // false when the scan was skipped (no motion, no map)
  double best_log_likelihood_per_beam = 0; // best particle's mean log p over the beams with a return
  double effective_sample_size = 0;        // 1 / sum w^2 after weighting, before resampling
  int num_beams = 0;                       // beams with a return scored per particle
  bool resampled = false;
  int injected = 0;                        // random particles added at this scan's resampling
  int kld_bins = 0;                        // KLD bins the predicted particles occupied (at a resampling)
  double w_slow = 0, w_fast = 0;           // augmented MCL fit averages (per-beam likelihood)
  bool lost = false;                       // best_log_likelihood_per_beam below the lost threshold
};

// Low-variance (systematic) resampling, PR table 4.4: `count` indices into `weights` (normalised),
// one comb of spacing 1/count starting at r in [0, 1/count). Index i is drawn floor or ceil of
// count * weights[i] times.
void low_variance_resample(const std::vector<double>& weights, int count, double r, std::vector<int>* indices);

class ParticleFilter {
 public:
  // Throws std::invalid_argument for KLD settings out of range (with kld.enabled): bounds not
  // 1 <= min_particles <= max_particles, or a bound, quantile or bin size that is not positive.
  explicit ParticleFilter(const ParticleFilterParams& params = {});

  // The map: set_map recomputes the sensor model's table; update_map only what changed (SLAM).
  void set_map(const OccupancyGrid& map);
  bool update_map(const OccupancyGrid& map);

  // Particles around a pose with the initial spread. The next update's odometry is the reference.
  void initialize_at(const Pose2D& pose = {});
  // Particles uniformly over the free cells of the map (set_map first). False when it has none.
  bool initialize_global();

  // One scan: predict, weight, estimate, resample. odom_start / odom_end: the odometry interpolated
  // at scan.start_utime() and scan.end_utime() (PoseBuffer::at). Returns the estimate at the end time.
  // `motion_end`: the same pose in a second odometry that the particles move by instead (see predict()),
  // or null.
  Pose2D update(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end,
                const Pose2D* motion_end = nullptr);

  // The steps of update(), for callers that put something in between (e.g. SLAM scan matching).
  // predict: returns whether the odometry moved (from the last update's odometry to odom_end). With a
  // `motion_end` (another odometry's reading, e.g. scan matching's) that also had a reading at the last
  // update, the particles move by that odometry's motion, with the action model's noise; odom_end still
  // says whether the robot moved (either moving is motion) and is the next step's reference.
  bool predict(const Pose2D& odom_end, const Pose2D* motion_end = nullptr);
  void weight(const LaserScan& scan, const Pose2D& odom_start, const Pose2D& odom_end);
  void resample_if_needed();

  const Pose2D& estimate() const { return estimate_; }
  const std::vector<Particle>& particles() const { return particles_; }
  const Particle& best_particle() const { return particles_[best_]; }
  std::size_t best_index() const { return best_; }
  // Replaces a particle's pose (e.g. after refining the best particle by scan matching).
  void set_particle_pose(std::size_t i, const Pose2D& pose);
  // Moves every particle (pose and parent pose) and the estimate by the rigid transform `t` of the map
  // frame: p -> compose(t, p). Full SLAM's loop closure re-anchors the cloud this way when the map
  // is rebuilt at optimised poses; weights and the odometry reference are unchanged.
  void transform_particles(const Pose2D& t);
  const FilterQuality& quality() const { return quality_; }
  const SensorModel& sensor_model() const { return sensor_; }
  const ParticleFilterParams& params() const { return params_; }
  bool initialized() const { return !particles_.empty(); }

 private:
  void normalize();
  void compute_estimate();
  void rebuild_free_cells(const OccupancyGrid& map);
  // The KLD-sampling count for the current (predicted) particles.
  int kld_particle_count();
  Pose2D random_free_pose();
  Pose2D random_local_pose();

  ParticleFilterParams params_;
  ActionModel action_;
  SensorModel sensor_;
  std::mt19937 rng_;
  std::vector<Particle> particles_;
  std::vector<double> log_w_;       // unnormalised log weights
  std::vector<double> log_lik_;     // this scan's summed log p per particle (unscaled)
  std::vector<double> weights_;     // scratch: normalised weights
  std::vector<int> indices_;        // scratch: resampling
  std::vector<Particle> scratch_;   // scratch: resampling
  std::vector<Pose2D> candidates_;  // scratch: injection candidates
  std::vector<double> cand_w_;
  std::vector<int> cand_idx_;
  std::vector<uint64_t> bin_keys_;  // scratch: KLD bins of the particles
  std::vector<std::size_t> free_cells_;
  GridGeometry free_geometry_;
  Pose2D odom_ref_;
  bool has_odom_ref_ = false;
  ActionModel motion_action_;  // predict()'s second odometry, and its reading at odom_ref_
  Pose2D motion_ref_;
  bool has_motion_ref_ = false;
  bool weighted_since_init_ = false;
  bool fit_initialized_ = false;
  std::size_t best_ = 0;
  Pose2D estimate_;
  FilterQuality quality_;
};

}  // namespace botlab
