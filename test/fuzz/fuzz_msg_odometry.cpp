// libFuzzer target: odometry_t from arbitrary bytes, then timed_pose_from_msg (heading wrapped), then
// SLAM's odometry check (common/odometry_continuity.hpp) after a plausible message: a NaN or infinite
// pose, or coordinates beyond the check's bound, are refused; anything else comes out finite.
#include <cmath>
#include <limits>

#include "common/lcm_convert.hpp"
#include "common/odometry_continuity.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  odometry_t msg;
  if (!botlab::fuzz::decode(data, size, &msg)) return 0;
  const botlab::TimedPose p = botlab::timed_pose_from_msg(msg);
  FUZZ_CHECK(p.utime == msg.utime);
  if (std::isfinite(msg.theta)) FUZZ_CHECK(p.pose.theta > -botlab::kPi - 1e-9 && p.pose.theta <= botlab::kPi + 1e-9);
  botlab::OdometryContinuity check;
  bool jumped = false;
  const int64_t before = p.utime > std::numeric_limits<int64_t>::min() + 20000 ? p.utime - 20000 : p.utime;
  FUZZ_CHECK(check.correct({before, {0.5, -0.25, 1.0}}, &jumped).has_value());
  const auto out = check.correct(p, &jumped);
  const double limit = botlab::OdometryContinuityParams{}.max_abs_coordinate_m;
  const bool usable = std::isfinite(msg.x) && std::isfinite(msg.y) && std::isfinite(msg.theta) &&
                      std::fabs(msg.x) <= limit && std::fabs(msg.y) <= limit;
  FUZZ_CHECK(out.has_value() == usable);
  if (out) FUZZ_CHECK(std::isfinite(out->pose.x) && std::isfinite(out->pose.y) && std::isfinite(out->pose.theta));
  return 0;
}
