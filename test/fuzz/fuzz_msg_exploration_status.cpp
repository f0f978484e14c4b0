// libFuzzer target: exploration_status_t from arbitrary bytes (its consumers add their checks here).
#include <lcmtypes/exploration_status_t.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  exploration_status_t msg;
  if (!botlab::fuzz::decode(data, size, &msg)) return 0;
  FUZZ_CHECK(static_cast<size_t>(msg.getEncodedSize()) <= size);
  return 0;
}
