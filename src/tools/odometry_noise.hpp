#pragma once
// Synthetic wheel odometry from a true trajectory: the odometry motion model of Probabilistic
// Robotics, section 5.4 (table 5.6, sample_motion_model_odometry), plus a systematic drift (a
// distance scale error and a heading bias per metre, as a miscalibrated wheel radius and wheelbase
// give). Used to give logs with corrected poses only (CARMEN "corrected" logs) a realistic odometry.
#include <cstdint>
#include <random>

#include "common/pose.hpp"

namespace botlab {

struct OdometryNoiseParams {
  // PR table 5.6: variances of the motion's three parts, from the motion itself.
  double alpha1 = 0.0;   // rotation variance per rotation^2 (rad^2 / rad^2)
  double alpha2 = 0.0;   // rotation variance per translation^2 (rad^2 / m^2)
  double alpha3 = 0.0;   // translation variance per translation^2 (m^2 / m^2)
  double alpha4 = 0.0;   // translation variance per rotation^2 (m^2 / rad^2)
  double scale_error = 0.01;          // odometry reports (1 + scale_error) x the true distance
  double heading_bias_per_m = 0.005;  // extra counter-clockwise rotation (rad) per metre travelled
  double min_translation_m = 1e-4;    // below this the heading of travel is undefined: pure rotation
  // A motion shorter than this gets the noise of a turn in place (rot1 = 0, rot2 = the whole turn),
  // as AMCL's differential model does for short moves (it uses 1 cm). Why: between poses a few cm
  // apart the direction of travel is the jitter of the poses, so rot1 and rot2 can be +-90 degrees
  // while the robot turned 30; PR table 5.6 would then draw translation noise from those two fake
  // turns (alpha4 (rot1^2 + rot2^2)) and give metres of error for a 2 cm move, which no wheel does.
  // The mean motion is still the exact one; only the variances change.
  double turn_in_place_below_m = 0.05;
};

// A motion decomposed as PR section 5.4 does: turn rot1, drive trans, turn rot2.
struct OdometryMotion {
  double rot1 = 0.0;
  double trans = 0.0;   // negative when driving backwards
  double rot2 = 0.0;
};

// The (rot1, trans, rot2) taking `from` to `to` (PR table 5.5, lines 2-4). A backward motion is a
// negative trans (so rot1 stays within +-pi/2); a motion shorter than min_translation_m is a pure turn.
OdometryMotion odometry_motion(const Pose2D& from, const Pose2D& to, double min_translation_m = 1e-4);
// The pose reached from p by the motion m.
Pose2D apply_odometry_motion(const Pose2D& p, const OdometryMotion& m);
// One noisy odometry reading of the true motion m (PR table 5.6 lines 2-4, sample() Gaussian with the
// given variance; the variances of a motion shorter than turn_in_place_below_m are those of a turn in
// place), then the systematic drift: trans scaled by (1 + scale_error) and
// heading_bias_per_m * |trans| added to rot2.
OdometryMotion sample_odometry_motion(const OdometryMotion& m, const OdometryNoiseParams& p, std::mt19937& rng);

// Integrates noisy odometry along a true trajectory: next(true pose) returns the odometry pose. The
// odometry starts at the first true pose. Same seed and poses, same output.
class OdometrySynthesizer {
 public:
  OdometrySynthesizer(const OdometryNoiseParams& params, uint32_t seed) : params_(params), rng_(seed) {}
  Pose2D next(const Pose2D& true_pose);

 private:
  OdometryNoiseParams params_;
  std::mt19937 rng_;
  bool started_ = false;
  Pose2D last_true_, odom_;
};

}  // namespace botlab
