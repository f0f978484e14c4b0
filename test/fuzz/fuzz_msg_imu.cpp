// libFuzzer target: mbot_imu_t from arbitrary bytes (read from logs by log_info --check and slam_eval): it
// decodes only when the bytes hold one such message (trailing bytes are ignored, as LCM does), and then
// re-encodes to the same header.
#include <cstring>
#include <vector>

#include <lcmtypes/mbot_imu_t.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mbot_imu_t msg;
  if (!botlab::fuzz::decode(data, size, &msg)) return 0;
  std::vector<uint8_t> again(static_cast<std::size_t>(msg.getEncodedSize()));
  FUZZ_CHECK(msg.encode(again.data(), 0, static_cast<int>(again.size())) == static_cast<int>(again.size()));
  FUZZ_CHECK(again.size() <= size);
  // The fingerprint and utime come back byte for byte.
  FUZZ_CHECK(std::memcmp(again.data(), data, 16) == 0);
  return 0;
}
