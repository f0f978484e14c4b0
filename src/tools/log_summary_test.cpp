#include "tools/log_summary.hpp"

#include <gtest/gtest.h>

#include <vector>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <lcmtypes/timestamp_t.hpp>

#include "common/channels.hpp"
#include "tools/message_types.hpp"

using namespace botlab;

namespace {
template <class Msg>
std::vector<uint8_t> encode(const Msg& m) {
  std::vector<uint8_t> b(m.getEncodedSize());
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}
lidar_t scan(int n, bool ascending) {
  lidar_t m{};
  m.num_ranges = n;
  for (int i = 0; i < n; ++i) {
    m.ranges.push_back(i == 0 ? 0.0f : 1.0f);
    m.thetas.push_back(ascending ? 0.1f * i : -0.1f * i);
    m.times.push_back(1000 * i);
    m.intensities.push_back(0.0f);
  }
  return m;
}
}  // namespace

TEST(MessageTypes, KnowsEveryTypeAndSharedFingerprints) {
  EXPECT_EQ(message_types().size(), 12u);
  EXPECT_EQ(message_type_names(lidar_t::getHash()), "lidar_t");
  EXPECT_EQ(message_type_names(pose_xyt_t::getHash()), "pose_xyt_t|odometry_t");
  EXPECT_EQ(message_type_names(12345), "");
  const auto b = encode(timestamp_t{});
  EXPECT_EQ(message_fingerprint(b.data(), static_cast<int>(b.size())), timestamp_t::getHash());
  EXPECT_TRUE(message_type_by_name("timestamp_t")->decodes(b.data(), static_cast<int>(b.size())));
  EXPECT_FALSE(message_type_by_name("timestamp_t")->decodes(b.data(), 4));
  EXPECT_EQ(channel_types(ChannelNames{}).at("LIDAR"), "lidar_t");
}

TEST(LogSummarizer, CountsRatesTypesAndChecks) {
  LogSummarizer s(channel_types(ChannelNames{}));
  const auto p = encode(pose_xyt_t{});
  const auto t = encode(timestamp_t{});
  for (int i = 0; i < 11; ++i) s.add("TRUE_POSE", p.data(), static_cast<int>(p.size()), 1000000 + 100000 * i);
  s.add("ODOMETRY", t.data(), static_cast<int>(t.size()), 1500000);  // wrong type on a known channel
  s.add("MINE", t.data(), static_cast<int>(t.size()), 1600000);      // unknown channel: not checked
  const auto a = encode(scan(10, true)), d = encode(scan(20, false));
  s.add("LIDAR", a.data(), static_cast<int>(a.size()), 2000000);
  s.add("LIDAR", d.data(), static_cast<int>(d.size()), 2200000);
  s.add("LIDAR", d.data(), static_cast<int>(d.size()) - 3, 2400000);  // cut short: undecodable
  const LogSummary sum = s.summary();
  EXPECT_EQ(sum.events, 16);
  EXPECT_DOUBLE_EQ(sum.duration_s(), 1.4);
  ASSERT_EQ(sum.channels.size(), 4u);
  EXPECT_EQ(sum.channels[0].channel, "LIDAR");  // sorted
  const ChannelSummary* tp = sum.find("TRUE_POSE");
  ASSERT_NE(tp, nullptr);
  EXPECT_EQ(tp->count, 11);
  EXPECT_NEAR(tp->rate_hz(), 10.0, 1e-9);
  EXPECT_EQ(tp->bytes, 11 * static_cast<int64_t>(p.size()));
  EXPECT_EQ(tp->type, "pose_xyt_t|odometry_t");
  EXPECT_EQ(tp->decoded, 11);
  const ChannelSummary* od = sum.find("ODOMETRY");
  EXPECT_EQ(od->mismatched, 1);
  EXPECT_EQ(od->type, "timestamp_t");
  EXPECT_TRUE(sum.find("MINE")->expected_type.empty());
  const ChannelSummary* li = sum.find("LIDAR");
  EXPECT_EQ(li->decoded, 2);
  EXPECT_EQ(li->undecodable, 1);
  EXPECT_EQ(li->lidar.min_beams, 10);
  EXPECT_EQ(li->lidar.max_beams, 20);
  EXPECT_EQ(li->lidar.ascending, 1);
  EXPECT_EQ(li->lidar.descending, 1);
  EXPECT_NEAR(li->lidar.zero_range_share, 2.0 / 30.0, 1e-12);
  EXPECT_EQ(sum.check_failures(), 2);
  const std::string text = format_summary(sum);
  EXPECT_NE(text.find("MISMATCH"), std::string::npos);
  EXPECT_NE(text.find("TRUE_POSE"), std::string::npos);
  EXPECT_NE(summary_json(sum).find("\"rate_hz\""), std::string::npos);
}
