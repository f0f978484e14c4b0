#pragma once
// The odometry motion model (Probabilistic Robotics 5.4, table 5.6, sample_motion_model_odometry).
// The relative odometry motion between two scans is split into rot1 (turn towards the direction of
// travel), trans (straight move) and rot2 (final turn); each particle then moves by a noisy copy of
// that motion, with noise that grows with the size of the motion (alpha1..alpha4).
//
// Two practical corrections to the book's version:
//  - Driving backwards: a reverse move would give rot1 ~ +-pi, which the noise terms alpha1*rot1^2
//    blow up into a huge spread. When |rot1| > pi/2 the move is taken as a backwards translation
//    (rot1 flipped by pi, trans negative), so backing up is a small rotation and a negative translation.
//  - No motion, no spread: when both the translation and the rotation are below small thresholds the
//    particles are left where they are (a stationary robot does not diffuse its particle cloud).
#include <random>

#include "common/param_schema.hpp"
#include "common/pose.hpp"

namespace botlab {

struct ActionModelParams {
  // Noise of table 5.6, as variances proportional to the squared motion:
  //   var(rot1) = alpha1 * rot1^2 + alpha2 * trans^2     (likewise for rot2)
  //   var(trans) = alpha3 * trans^2 + alpha4 * (rot1^2 + rot2^2)
  // Defaults tuned for an Mbot (wheel odometry, 5 Hz scans, ~0.2 m/s, ~5 cm and a few degrees per scan):
  // about 10% of a turn, 0.2 rad per metre driven, 10% of a translation, 3 cm per radian turned.
  double alpha1 = 0.01;   // rad^2 per rad^2: rotation noise from rotation
  double alpha2 = 0.04;   // rad^2 per m^2: rotation noise from translation
  double alpha3 = 0.01;   // m^2 per m^2: translation noise from translation
  double alpha4 = 0.001;  // m^2 per rad^2: translation noise from rotation
  // Odometry that misreads a step by far more than the noise above (wheel slip; a noisier odometer, or
  // scans far apart, as on a building log's long steps): this share of the samples moves by the
  // noise above with its standard deviations times wide_sigma_scale, a mixture with heavy tails. A
  // prediction that misses the truth cannot be recovered by any particle count; widening every sample
  // instead costs accuracy where the odometry is good, while here the scan picks the narrow samples on
  // small steps and the wide ones where the odometry misread. The wider cloud is paid for by KLD
  // sampling's larger count on large steps (ParticleFilterParams::kld). 0: the book's single Gaussian.
  double wide_fraction = 0.5;
  double wide_sigma_scale = 6.0;
  // Below both thresholds the robot has not moved: no prediction, no spread.
  double min_trans_m = 0.001;
  double min_rot_rad = 0.002;
  // Translations below this are too short to define a direction of travel: rot1 = 0 and the
  // translation is the displacement projected on the heading.
  double min_trans_for_direction_m = 0.002;
};
// The noise parameters by name, with their docs and ranges.
ParamSchema action_model_param_schema(ActionModelParams* p);

// The motion between two odometry poses in rot1-trans-rot2 form (trans < 0 when driving backwards).
struct OdometryMotion {
  double rot1 = 0.0;
  double trans = 0.0;
  double rot2 = 0.0;
  bool moved = false;
};

// Decomposes the odometry motion from `prev` to `cur` (PR table 5.6, first three lines) with the
// backwards-driving and no-motion corrections above.
OdometryMotion decompose_odometry(const Pose2D& prev, const Pose2D& cur, const ActionModelParams& params);

class ActionModel {
 public:
  explicit ActionModel(const ActionModelParams& params = {}) : params_(params) {}

  // Sets the motion for this step: odometry at the previous scan and at this scan's end time.
  // Returns whether the robot moved (when it did not, sample() returns the pose unchanged).
  bool set_motion(const Pose2D& odom_prev, const Pose2D& odom_cur);

  // One sample of the new pose of a particle at `pose` (PR table 5.6, noisy rot1, trans, rot2).
  Pose2D sample(const Pose2D& pose, std::mt19937& rng) const;

  const OdometryMotion& motion() const { return motion_; }
  // Standard deviations of the three motion components for the current motion.
  double sigma_rot1() const { return sigma_rot1_; }
  double sigma_trans() const { return sigma_trans_; }
  double sigma_rot2() const { return sigma_rot2_; }
  const ActionModelParams& params() const { return params_; }

 private:
  ActionModelParams params_;
  OdometryMotion motion_;
  double sigma_rot1_ = 0.0, sigma_trans_ = 0.0, sigma_rot2_ = 0.0;
};

}  // namespace botlab
