// libFuzzer target: odometry_t from arbitrary bytes, then timed_pose_from_msg (heading wrapped).
#include <cmath>

#include "common/lcm_convert.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  odometry_t msg;
  if (!botlab::fuzz::decode(data, size, &msg)) return 0;
  const botlab::TimedPose p = botlab::timed_pose_from_msg(msg);
  FUZZ_CHECK(p.utime == msg.utime);
  if (std::isfinite(msg.theta)) FUZZ_CHECK(p.pose.theta > -botlab::kPi - 1e-9 && p.pose.theta <= botlab::kPi + 1e-9);
  return 0;
}
