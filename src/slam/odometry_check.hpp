#pragma once
// Odometry that the scans contradict, as a plain check beside the estimator: a stretch of travel over which
// the estimate (what the scans made of it) and odometry differ by far more than odometry drifts in normal
// running (odometry that lies: a wrong wheel radius or wheelbase, slip), and odometry that stands still
// while consecutive scans show the robot moving (frozen odometry). It only counts; the estimator goes on.
#include <cstdint>
#include <vector>

#include "common/laser_scan.hpp"
#include "common/pose.hpp"

namespace botlab {

struct OdometryCheckParams {
  // Stretches end after this much odometry travel or turning; over one, estimate and odometry disagree when
  // their translations differ by more than both the absolute bound and the share of the stretch, or their
  // headings by more than the heading bound.
  double stretch_m = 1.0;
  double stretch_rad = 1.571;
  double disagree_trans_m = 0.1;
  double disagree_fraction = 0.2;
  double disagree_rot_rad = 0.2;
  // Odometry below both says "no motion".
  double still_trans_m = 0.001;
  double still_rot_rad = 0.002;
  // The scans show motion when at least changed_share of the beams two consecutive scans both saw changed
  // their range by more than beam_change_m (a person walking past changes a few beams, motion most).
  double beam_change_m = 0.02;
  double changed_share = 0.5;
  // Frozen: this many consecutive scans of still odometry with changing scans.
  int frozen_min_scans = 10;
};

class OdometryCheck {
 public:
  explicit OdometryCheck(const OdometryCheckParams& params = {}) : p_(params) {}
  // One processed scan: odometry's and the estimate's motion since the previous scan, and the scan itself.
  void add(const Pose2D& odometry_step, const Pose2D& estimate_step, const LaserScan& scan);
  // Stretches of travel compared, and those that disagreed.
  int64_t stretches() const { return stretches_; }
  int64_t disagreements() const { return disagreements_; }
  // Scans counted while the odometry was frozen (the runs of at least frozen_min_scans).
  int64_t frozen_scans() const { return frozen_scans_; }

 private:
  bool scan_moved(const LaserScan& scan) const;
  OdometryCheckParams p_;
  std::vector<float> previous_ranges_;  // reused: assignment keeps its storage
  bool have_previous_ = false;
  int still_changing_run_ = 0;
  Pose2D odometry_stretch_, estimate_stretch_;  // motion since the stretch began
  double travelled_m_ = 0.0, turned_rad_ = 0.0;
  int64_t stretches_ = 0, disagreements_ = 0, frozen_scans_ = 0;
};

}  // namespace botlab
