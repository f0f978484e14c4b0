#include "mbot/clock_sync.hpp"

#include <gtest/gtest.h>

namespace botlab {
namespace {

TEST(ClockSync, TheLeastDelayedMessageSetsTheOffset) {
  ClockSync c;
  EXPECT_FALSE(c.valid());
  // Sender clock = local + 5 s; messages delayed by 300, 20 and 100 ms.
  const int64_t off = 5'000'000;
  c.observe(1'000'000 + off, 1'300'000);
  c.observe(2'000'000 + off, 2'020'000);
  c.observe(3'000'000 + off, 3'100'000);
  ASSERT_TRUE(c.valid());
  EXPECT_EQ(c.offset(), off - 20'000);
  // The sender's present is known to within the least delay (20 ms).
  EXPECT_EQ(c.now(4'000'000), 4'000'000 + off - 20'000);
}

TEST(ClockSync, AClockJumpBackResets) {
  ClockSync c;
  c.observe(100'000'000, 1'000'000);
  c.observe(1'000, 1'100'000);  // a restarted simulator: its clock starts over
  EXPECT_EQ(c.offset(), 1'000 - 1'100'000);
}

}  // namespace
}  // namespace botlab
