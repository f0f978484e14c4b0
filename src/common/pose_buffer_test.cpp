#include <gtest/gtest.h>

#include "common/pose_buffer.hpp"

using namespace botlab;

TEST(PoseBuffer, InterpolatesBetweenNeighbours) {
  PoseBuffer b;
  ASSERT_TRUE(b.add({0, {0, 0, 0}}));
  ASSERT_TRUE(b.add({1000, {1, 0, 0}}));
  ASSERT_TRUE(b.add({2000, {1, 1, kPi / 2}}));
  auto p = b.at(1500);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 1.0, 1e-12);
  EXPECT_NEAR(p->y, 0.5, 1e-12);
  EXPECT_NEAR(p->theta, kPi / 4, 1e-12);
}

TEST(PoseBuffer, RefusesOutOfOrderAndOutOfRange) {
  PoseBufferParams params;
  params.max_extrapolation_us = 100;
  PoseBuffer b(params);
  EXPECT_FALSE(b.at(0));
  ASSERT_TRUE(b.add({1000, {0, 0, 0}}));
  EXPECT_FALSE(b.add({1000, {5, 0, 0}}));
  EXPECT_FALSE(b.add({500, {5, 0, 0}}));
  ASSERT_TRUE(b.add({2000, {1, 0, 0}}));
  EXPECT_TRUE(b.at(2050));
  EXPECT_FALSE(b.at(2200));
  EXPECT_FALSE(b.at(800));
}

TEST(PoseBuffer, DropBeforeKeepsQueryAnswerable) {
  PoseBuffer b;
  for (int i = 0; i < 10; ++i) b.add({i * 100, {double(i), 0, 0}});
  b.drop_before(450);
  EXPECT_EQ(b.front().utime, 400);
  auto p = b.at(450);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 4.5, 1e-12);
}

TEST(PoseBuffer, CapacityBoundsMemory) {
  PoseBufferParams params;
  params.capacity = 5;
  PoseBuffer b(params);
  for (int i = 0; i < 100; ++i) b.add({i, {0, 0, 0}});
  EXPECT_EQ(b.size(), 5u);
  EXPECT_EQ(b.front().utime, 95);
}
