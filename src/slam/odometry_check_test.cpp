#include "slam/odometry_check.hpp"

#include <gtest/gtest.h>

namespace botlab {
namespace {

LaserScan scan_at(float range, int n = 20) {
  LaserScan s;
  s.ranges.assign(n, range);
  s.thetas.assign(n, 0.0f);
  s.times.assign(n, 0);
  return s;
}

TEST(OdometryCheck, AStretchTheScansCorrectFarBeyondDriftIsADisagreement) {
  OdometryCheck c;  // stretches of 1 m (steps of 0.125 m add up exactly)
  for (int k = 0; k < 8; ++k) c.add({0.125, 0.0, 0.0}, {0.1225, 0.0, 0.0}, scan_at(2.0f));  // 2% off: drift
  EXPECT_EQ(c.stretches(), 1);
  EXPECT_EQ(c.disagreements(), 0);
  for (int k = 0; k < 8; ++k) c.add({0.125, 0.0, 0.0}, {0.09375, 0.0, 0.0}, scan_at(2.0f));  // a third long: lies
  EXPECT_EQ(c.stretches(), 2);
  EXPECT_EQ(c.disagreements(), 1);
  for (int k = 0; k < 8; ++k) c.add({0.125, 0.0, 0.0}, {0.125, 0.0, 0.03}, scan_at(2.0f));  // a turn it missed
  EXPECT_EQ(c.disagreements(), 2);
  for (int k = 0; k < 4; ++k) c.add({0.0, 0.0, 0.4}, {0.0, 0.0, 0.4}, scan_at(2.0f));  // a turn in place
  EXPECT_EQ(c.stretches(), 4);
  EXPECT_EQ(c.disagreements(), 2);
  EXPECT_EQ(c.frozen_scans(), 0);
}

TEST(OdometryCheck, StillOdometryWhileTheScansChangeIsFrozenAfterARun) {
  OdometryCheckParams p;
  p.frozen_min_scans = 3;
  OdometryCheck c(p);
  float r = 3.0f;
  c.add({}, {}, scan_at(r));
  for (int k = 0; k < 2; ++k) c.add({}, {}, scan_at(r -= 0.1f));
  EXPECT_EQ(c.frozen_scans(), 0);  // a run of two: not yet
  c.add({}, {}, scan_at(r -= 0.1f));
  EXPECT_EQ(c.frozen_scans(), 3);
  c.add({}, {}, scan_at(r -= 0.1f));
  EXPECT_EQ(c.frozen_scans(), 4);
  c.add({}, {}, scan_at(r));  // the scans stop changing: a robot that really stands still
  c.add({}, {}, scan_at(r));
  EXPECT_EQ(c.frozen_scans(), 4);
  c.add({0.1, 0.0, 0.0}, {0.1, 0.0, 0.0}, scan_at(r -= 0.1f));  // moving odometry is never frozen
  EXPECT_EQ(c.frozen_scans(), 4);
}

TEST(OdometryCheck, SomeoneWalkingPastAStandingRobotIsNotFrozenOdometry) {
  OdometryCheckParams p;
  p.frozen_min_scans = 3;
  OdometryCheck c(p);
  for (int k = 0; k < 10; ++k) {
    LaserScan s = scan_at(3.0f);
    for (int i = 0; i < 4; ++i) s.ranges[(k + i) % s.size()] = 1.0f;  // a fifth of the beams on a person
    c.add({}, {}, s);
  }
  EXPECT_EQ(c.frozen_scans(), 0);
}

}  // namespace
}  // namespace botlab
