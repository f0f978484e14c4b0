#include <gtest/gtest.h>

#include <cstdlib>

#include "common/lcm_url.hpp"

using namespace botlab;

TEST(LcmUrl, DefaultStaysOnTheMachine) {
  unsetenv("LCM_DEFAULT_URL");
  EXPECT_EQ(resolve_lcm_url(), "udpm://239.255.76.67:7667?ttl=0");
}

TEST(LcmUrl, EnvironmentThenFlagOverride) {
  setenv("LCM_DEFAULT_URL", "udpm://239.255.76.67:7668?ttl=0", 1);
  EXPECT_EQ(resolve_lcm_url(), "udpm://239.255.76.67:7668?ttl=0");
  EXPECT_EQ(resolve_lcm_url("memq://"), "memq://");
  unsetenv("LCM_DEFAULT_URL");
}
