// Short soaks: 2 simulated minutes of the obstacle-arena circuit, repeated, once with
// MCL (and mapping from the estimates) and once with full SLAM (SlamSystem building its own map). The
// localization error stays within the localization targets every minute and the memory does not grow from
// minute 1 to minute 2. The 30-minute runs are scripts/soak.sh (both modes).
#include <cstdio>

#include <gtest/gtest.h>

#include "soak_run.hpp"

using namespace botlab_test;

namespace {

void check_short_soak(SoakMode mode, double min_correlation) {
  SoakParams p;
  p.mode = mode;
  p.minutes = 2.0;
  p.memory_at_minutes = {1.0, 2.0};
  const SoakReport r = run_soak(p, [](const SoakMinute& m) {
    std::printf("minute %d: %d scans, error mean %.4f m, max %.4f m, max heading %.2f deg\n", m.minute, m.scans,
                m.mean_error_m, m.max_error_m, m.max_heading_error_rad * 180.0 / M_PI);
  });
  ASSERT_FALSE(r.route_failed);
  ASSERT_EQ(r.minutes.size(), 2u);
  ASSERT_GE(r.laps, 1) << "the route should have been repeated at least once in 2 minutes";
  std::printf("%s: %d scans, %d laps: error mean %.4f m, max %.4f m; %d scans lost; map correlation %.3f\n",
              soak_mode_name(mode), r.scans, r.laps, r.mean_error_m, r.max_error_m, r.lost_scans, r.map_correlation);
  for (const SoakMinute& m : r.minutes) {
    EXPECT_GT(m.scans, 250) << "minute " << m.minute;
    EXPECT_LE(m.mean_error_m, 0.03) << "minute " << m.minute;
    EXPECT_LE(m.max_error_m, 0.10) << "minute " << m.minute;
  }
  EXPECT_EQ(r.lost_scans, 0);
  EXPECT_GE(r.map_correlation, min_correlation);
  if (mode == SoakMode::kFullSlam) {
    EXPECT_GT(r.scans_mapped, 300);
  }
  ASSERT_EQ(r.memory.size(), 2u);
  for (const SoakMemory& m : r.memory)
    std::printf("minute %.0f: VmHWM %ld kB, VmRSS %ld kB\n", m.minute, m.vm_hwm_kb, m.vm_rss_kb);
#if defined(__SANITIZE_ADDRESS__)
  // ASan's quarantine holds freed memory back for reuse: peak memory says nothing about leaks there
  // (LeakSanitizer checks those at exit).
#else
  if (r.memory[0].vm_hwm_kb > 0) {
    EXPECT_LE(r.memory[1].vm_hwm_kb - r.memory[0].vm_hwm_kb, 2048) << "kB grown";
  }
#endif
}

}  // namespace

TEST(Soak, LocalizationTwoSimulatedMinutesStayWithinTheTargetsWithoutMemoryGrowth) {
  check_short_soak(SoakMode::kLocalization, 0.8);
}

TEST(Soak, FullSlamTwoSimulatedMinutesStayWithinTheTargetsWithoutMemoryGrowth) {
  check_short_soak(SoakMode::kFullSlam, 0.8);
}
