// libFuzzer target: mbot_motor_command_t from arbitrary bytes (its consumers add their checks here).
#include <lcmtypes/mbot_motor_command_t.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mbot_motor_command_t msg;
  if (!botlab::fuzz::decode(data, size, &msg)) return 0;
  FUZZ_CHECK(msg.getEncodedSize() == 8 + 8 + 4 + 4);
  return 0;
}
