#include <gtest/gtest.h>

#include <vector>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_subscribe.hpp"

using namespace botlab;

// memq:// is LCM's in-process queue: no network, so no port to share with other tests.
TEST(CheckedSubscriber, SkipsMessagesThatWouldThrowInLcmsDecode) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  CheckedSubscriber sub(lcm);
  std::vector<std::string> warnings;
  sub.set_warning_sink([&](const std::string& w) { warnings.push_back(w); });
  std::vector<int> beams;
  sub.subscribe<lidar_t>("LIDAR", [&](const lidar_t& m, const std::string& ch) {
    EXPECT_EQ(ch, "LIDAR");
    beams.push_back(m.num_ranges);
  });

  lidar_t good{};
  good.num_ranges = 2;
  good.ranges = {1, 2};
  good.thetas = {0, 1};
  good.times = {5, 6};
  good.intensities = {0, 0};
  std::vector<uint8_t> bad(good.getEncodedSize());
  good.encode(bad.data(), 0, static_cast<int>(bad.size()));
  for (int i = 0; i < 4; ++i) bad[16 + i] = 0xff;  // num_ranges = -1: lcm-gen's decode throws

  lcm.publish("LIDAR", bad.data(), static_cast<unsigned>(bad.size()));
  lcm.publish("LIDAR", &good);
  pose_xyt_t other{};
  lcm.publish("LIDAR", &other);  // another type on the channel
  for (int i = 0; i < 3; ++i) EXPECT_NO_THROW(lcm.handleTimeout(100));

  EXPECT_EQ(beams, (std::vector<int>{2}));
  EXPECT_EQ(sub.dropped(), 2);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("LIDAR"), std::string::npos);
}
