#include "slam/odometry_check.hpp"

#include <algorithm>
#include <cmath>

#include "common/angles.hpp"

namespace botlab {

bool OdometryCheck::scan_moved(const LaserScan& scan) const {
  if (!have_previous_ || previous_ranges_.size() != scan.size()) return false;
  int seen = 0, changed = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (scan.ranges[i] <= 0.0f || previous_ranges_[i] <= 0.0f) continue;
    ++seen;
    changed += std::fabs(scan.ranges[i] - previous_ranges_[i]) > p_.beam_change_m;
  }
  return seen > 0 && changed >= p_.changed_share * seen;
}

void OdometryCheck::add(const Pose2D& odometry_step, const Pose2D& estimate_step, const LaserScan& scan) {
  odometry_stretch_ = compose(odometry_stretch_, odometry_step);
  estimate_stretch_ = compose(estimate_stretch_, estimate_step);
  const double odo_trans = std::hypot(odometry_step.x, odometry_step.y);
  travelled_m_ += odo_trans;
  turned_rad_ += std::fabs(odometry_step.theta);
  if (travelled_m_ >= p_.stretch_m || turned_rad_ >= p_.stretch_rad) {
    ++stretches_;
    const Pose2D& o = odometry_stretch_;
    const Pose2D& e = estimate_stretch_;
    const double diff_trans = std::hypot(e.x - o.x, e.y - o.y);
    const bool trans_off = diff_trans > p_.disagree_trans_m && diff_trans > p_.disagree_fraction * travelled_m_;
    if (trans_off || std::fabs(angle_diff(e.theta, o.theta)) > p_.disagree_rot_rad) ++disagreements_;
    odometry_stretch_ = estimate_stretch_ = Pose2D{};
    travelled_m_ = turned_rad_ = 0.0;
  }

  const bool still = odo_trans < p_.still_trans_m && std::fabs(odometry_step.theta) < p_.still_rot_rad;
  if (still && scan_moved(scan)) {
    if (++still_changing_run_ == p_.frozen_min_scans) frozen_scans_ += p_.frozen_min_scans;
    else if (still_changing_run_ > p_.frozen_min_scans) ++frozen_scans_;
  } else {
    still_changing_run_ = 0;
  }
  previous_ranges_ = scan.ranges;
  have_previous_ = true;
}

}  // namespace botlab
