// libFuzzer target: mbot_encoder_t from arbitrary bytes (read from logs by log_info --check and slam_eval):
// decoding and re-encoding round-trip (fuzz_support.hpp, check_round_trip).
#include <lcmtypes/mbot_encoder_t.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return botlab::fuzz::check_round_trip<mbot_encoder_t>(data, size);
}
