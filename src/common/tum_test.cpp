#include <gtest/gtest.h>

#include <fstream>

#include "common/tum.hpp"

using namespace botlab;

TEST(Tum, RoundTrip) {
  const std::string path = ::testing::TempDir() + "/t.tum";
  std::vector<TimedPose> poses{{1000000, {1, 2, 0.5}}, {1100000, {-1, 0.25, -3.0}}};
  write_tum(path, poses);
  const auto back = read_tum(path);
  ASSERT_EQ(back.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].utime, poses[i].utime);
    EXPECT_NEAR(back[i].pose.x, poses[i].pose.x, 1e-6);
    EXPECT_NEAR(back[i].pose.theta, poses[i].pose.theta, 1e-6);
  }
}

TEST(Tum, BadLineIsNamed) {
  const std::string path = ::testing::TempDir() + "/bad.tum";
  std::ofstream(path) << "1 0 0 0 0 0 0 1\n2 0 0\n";
  try {
    read_tum(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
}
