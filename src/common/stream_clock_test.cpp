#include "common/stream_clock.hpp"

#include <cstdint>
#include <random>

#include <gtest/gtest.h>

using namespace botlab;

namespace {
constexpr int64_t kStart = 1'700'000'000'000'000;  // a wall-clock stamp, microseconds
constexpr int64_t kPeriod = 20'000;                // 50 Hz

// Message k of a steady stream: stamped and arriving every kPeriod (arrival on another clock).
int64_t stamp(int k) { return kStart + kPeriod * k; }
int64_t arrival(int k) { return 5'000'000 + kPeriod * k; }

// Feeds messages [from, to) of the steady stream; returns how many were accepted.
int feed(StreamClock* c, int from, int to) {
  int n = 0;
  for (int k = from; k < to; ++k) n += c->check(stamp(k), arrival(k)) == StampVerdict::kAccept;
  return n;
}
}  // namespace

TEST(StreamClock, ASteadyStreamIsAccepted) {
  StreamClock c;
  EXPECT_EQ(feed(&c, 0, 500), 500);
  EXPECT_EQ(c.outliers(), 0);
  EXPECT_EQ(c.reference(), stamp(499));
}

TEST(StreamClock, OutliersInEitherDirectionAreCountedAndNeverTheReference) {
  for (const int64_t bad : {int64_t{1} << 62, int64_t{1} << 60, stamp(100) + 3'600'000'000, int64_t{0},
                            stamp(100) - 3'600'000'000, int64_t{-5}, INT64_MIN, INT64_MAX}) {
    StreamClock c;
    feed(&c, 0, 100);
    EXPECT_EQ(c.check(bad, arrival(100)), StampVerdict::kOutlier) << bad;
    EXPECT_EQ(c.outliers(), 1) << bad;
    EXPECT_EQ(c.reference(), stamp(99)) << bad;
    // The honest stream goes on being accepted after it.
    EXPECT_EQ(feed(&c, 101, 300), 199) << bad;
    EXPECT_EQ(c.restarts(), 0) << bad;
  }
}

TEST(StreamClock, ScatteredOutliersNeverMakeARestart) {
  // Random stamps (random bodies that decode) between honest messages, even several in a row: they do
  // not agree with each other, so they are all outliers.
  std::mt19937_64 rng(5);
  StreamClock c;
  feed(&c, 0, 10);
  int honest = 0;
  for (int k = 10; k < 2000; ++k) {
    if (k % 7 < 4) {
      EXPECT_EQ(c.check(static_cast<int64_t>(rng()), arrival(k)), StampVerdict::kOutlier) << k;
    } else {
      ASSERT_EQ(c.check(stamp(k), arrival(k)), StampVerdict::kAccept) << k;
      ++honest;
    }
  }
  EXPECT_EQ(c.restarts(), 0);
  EXPECT_EQ(c.accepted(), 10 + honest);
}

TEST(StreamClock, RepeatedCopiesOfOneOutlierAreNotARestart) {
  StreamClock c;
  feed(&c, 0, 10);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(c.check(int64_t{1} << 60, arrival(10 + i)), StampVerdict::kOutlier);
  EXPECT_EQ(c.restarts(), 0);
  EXPECT_EQ(feed(&c, 30, 40), 10);
}

TEST(StreamClock, ATrueRestartIsFollowedAfterTheConfirmation) {
  // A replayed log: the stamps start again an hour earlier and go on steadily.
  for (const int64_t shift : {int64_t{-3'600'000'000}, int64_t{86'400'000'000}}) {
    StreamClockParams p;
    StreamClock c(p);
    feed(&c, 0, 100);
    int k = 100;
    for (; k < 100 + p.confirm_count - 1; ++k)
      EXPECT_EQ(c.check(stamp(k) + shift, arrival(k)), StampVerdict::kOutlier) << k;
    EXPECT_EQ(c.check(stamp(k) + shift, arrival(k)), StampVerdict::kRestart);
    EXPECT_EQ(c.reference(), stamp(k) + shift);
    EXPECT_EQ(c.restarts(), 1);
    ++k;
    for (int end = k + 100; k < end; ++k) ASSERT_EQ(c.check(stamp(k) + shift, arrival(k)), StampVerdict::kAccept) << k;
    // The old stream is now the outlier.
    EXPECT_EQ(c.check(stamp(k), arrival(k)), StampVerdict::kOutlier);
  }
}

TEST(StreamClock, AnHonestMessageBreaksARunOfOutliers) {
  StreamClockParams p;
  StreamClock c(p);
  feed(&c, 0, 10);
  const int64_t shift = 3'600'000'000;
  for (int round = 0; round < 10; ++round) {
    for (int i = 0; i < p.confirm_count - 1; ++i) {
      const int k = 10 + round * p.confirm_count + i;
      EXPECT_EQ(c.check(stamp(k) + shift, arrival(k)), StampVerdict::kOutlier);
    }
    const int k = 10 + round * p.confirm_count + p.confirm_count - 1;
    EXPECT_EQ(c.check(stamp(k), arrival(k)), StampVerdict::kAccept);
  }
  EXPECT_EQ(c.restarts(), 0);
}

TEST(StreamClock, APausedStreamResumesAndAFastReplayIsFollowed) {
  StreamClock c;
  feed(&c, 0, 10);
  // A minute without messages: the stamps resume a minute later, as does the arrival.
  EXPECT_EQ(c.check(stamp(10) + 60'000'000, arrival(10) + 60'000'000), StampVerdict::kAccept);
  // A replay at 8x: stamps advance 8 times faster than arrival.
  StreamClock r;
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(r.check(kStart + 8 * kPeriod * k, arrival(k)), StampVerdict::kAccept) << k;
}

TEST(StreamClock, SlightlyLateMessagesAreAcceptedButDoNotMoveTheReference) {
  StreamClock c;
  feed(&c, 0, 100);
  EXPECT_EQ(c.check(stamp(99) - 1'000'000, arrival(100)), StampVerdict::kAccept);
  EXPECT_EQ(c.reference(), stamp(99));
}

TEST(StreamClock, AFirstMessageFromTheFarFutureIsLeftBehindAfterTheConfirmation) {
  // Nothing to compare the first message with: it is the reference until the honest stream confirms.
  StreamClockParams p;
  StreamClock c(p);
  EXPECT_EQ(c.check(int64_t{1} << 60, arrival(0)), StampVerdict::kAccept);
  int k = 1;
  for (; k < p.confirm_count; ++k) EXPECT_EQ(c.check(stamp(k), arrival(k)), StampVerdict::kOutlier);
  EXPECT_EQ(c.check(stamp(k), arrival(k)), StampVerdict::kRestart);
  EXPECT_EQ(feed(&c, k + 1, k + 50), 49);
}

TEST(ChannelClocks, EachChannelIsItsOwnStream) {
  ChannelClocks c;
  EXPECT_EQ(c.check("SLAM_POSE", stamp(0), arrival(0)), StampVerdict::kAccept);
  // Another channel on another clock is not an outlier of the first.
  EXPECT_EQ(c.check("TRUE_POSE", 1'000, arrival(0)), StampVerdict::kAccept);
  EXPECT_EQ(c.check("SLAM_POSE", int64_t{1} << 60, arrival(1)), StampVerdict::kOutlier);
  EXPECT_EQ(c.check("TRUE_POSE", 21'000, arrival(1)), StampVerdict::kAccept);
  EXPECT_EQ(c.outliers(), 1);
  ASSERT_NE(c.clock("SLAM_POSE"), nullptr);
  EXPECT_EQ(c.clock("SLAM_POSE")->reference(), stamp(0));
  EXPECT_EQ(c.clock("NOPE"), nullptr);
}
