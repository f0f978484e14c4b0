// libFuzzer target: particles_t from arbitrary bytes; every particle's poses through timed_pose_from_msg.
#include <lcmtypes/particles_t.hpp>

#include "common/lcm_convert.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  particles_t msg;
  if (!botlab::fuzz::decode(data, size, &msg)) return 0;
  FUZZ_CHECK(msg.num_particles >= 0 && msg.particles.size() == static_cast<size_t>(msg.num_particles));
  double weight = 0.0;
  for (const auto& p : msg.particles) {
    weight += p.weight;
    (void)botlab::timed_pose_from_msg(p.pose);
    (void)botlab::timed_pose_from_msg(p.parent_pose);
  }
  (void)weight;
  return 0;
}
