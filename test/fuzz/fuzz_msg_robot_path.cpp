// libFuzzer target: robot_path_t from arbitrary bytes, then the controller's entry conversion
// path_from_msg (planning/path_msg.hpp): as many poses as the message holds, headings wrapped.
#include <cmath>

#include <lcmtypes/robot_path_t.hpp>

#include "fuzz_support.hpp"
#include "planning/path_msg.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  robot_path_t msg;
  if (!botlab::fuzz::decode(data, size, &msg)) return 0;
  FUZZ_CHECK(msg.path_length >= 0 && msg.path.size() == static_cast<size_t>(msg.path_length));
  const auto path = botlab::path_from_msg(msg);
  FUZZ_CHECK(path.size() == msg.path.size());
  for (const auto& p : path)
    if (std::isfinite(p.theta)) FUZZ_CHECK(p.theta > -botlab::kPi - 1e-9 && p.theta <= botlab::kPi + 1e-9);
  return 0;
}
