// libFuzzer target: timestamp_t (MBOT_TIMESYNC) from arbitrary bytes, then the motion controller's clock
// estimate (mbot/clock_sync.hpp) that consumes it: any stamp, however absurd, must leave the estimate
// usable (no overflow; a plausible stamp afterwards still gives the sender's time).
#include <lcmtypes/timestamp_t.hpp>

#include "fuzz_support.hpp"
#include "mbot/clock_sync.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  timestamp_t msg;
  if (!botlab::fuzz::decode(data, size, &msg)) return 0;
  constexpr int64_t kLocal = 5'000'000'000;  // the receiver's monotonic clock: 5000 s after boot
  botlab::ClockSync clock;
  clock.observe(msg.utime, kLocal);
  if (clock.valid()) (void)clock.now(kLocal + 1000);
  // A sane sender (its clock 1000 s ahead) observed afterwards: the estimate follows it.
  clock.observe(kLocal + 1'000'000'000, kLocal + 10);
  FUZZ_CHECK(clock.valid());
  const int64_t now = clock.now(kLocal + 20);
  FUZZ_CHECK(now >= kLocal + 1'000'000'000 - botlab::ClockSync::kResetUs);
  return 0;
}
