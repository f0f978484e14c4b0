// soak: the long soak run as a program, for scripts/soak.sh. Prints the localization
// error for every simulated minute, the peak (VmHWM) and current (VmRSS) memory at the chosen minutes,
// and a JSON summary with --json. --mode localization (MCL on the true map, plus mapping) or slam (full
// SLAM: SlamSystem building its own map).
//   soak --mode slam --minutes 30 --memory-at 5 --memory-at 30 --json soak.json
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "soak_run.hpp"

int main(int argc, char** argv) {
  CLI::App app{"soak: the simulator with localization or full SLAM for a long simulated run in the obstacle arena"};
  botlab_test::SoakParams p;
  p.minutes = 30.0;
  std::string json_path;
  const std::map<std::string, botlab_test::SoakMode> modes{{"localization", botlab_test::SoakMode::kLocalization},
                                                           {"slam", botlab_test::SoakMode::kFullSlam}};
  app.add_option("--mode", p.mode, "localization (MCL on the true map, plus mapping) or slam (full SLAM)")
      ->transform(CLI::CheckedTransformer(modes, CLI::ignore_case))
      ->capture_default_str();
  app.add_option("--minutes", p.minutes, "simulated minutes")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--memory-at", p.memory_at_minutes, "sample the memory at these minutes (default 5 and the end)");
  app.add_option("--seed", p.seed, "simulator and filter seed")->capture_default_str();
  app.add_option("--num-particles", p.num_particles, "particles (default 1000 in localization, 300 in slam)")
      ->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "write the report here as JSON");
  CLI11_PARSE(app, argc, argv);
  if (p.memory_at_minutes.empty()) p.memory_at_minutes = {std::min(5.0, p.minutes), p.minutes};

  std::printf("soak: %s, %.1f simulated minutes, seed %u\n", botlab_test::soak_mode_name(p.mode), p.minutes, p.seed);
  const botlab_test::SoakReport r = botlab_test::run_soak(p, [](const botlab_test::SoakMinute& m) {
    std::printf("minute %3d: %4d scans, error mean %.4f m, max %.4f m, max heading %.2f deg\n", m.minute, m.scans,
                m.mean_error_m, m.max_error_m, m.max_heading_error_rad * 180.0 / M_PI);
    std::fflush(stdout);
  });
  for (const auto& m : r.memory)
    std::printf("memory at minute %.1f: VmHWM %ld kB, VmRSS %ld kB\n", m.minute, m.vm_hwm_kb, m.vm_rss_kb);
  std::printf("total: %d scans, %d laps, error mean %.4f m, max %.4f m, %d scans lost, map correlation %.3f%s\n",
              r.scans, r.laps, r.mean_error_m, r.max_error_m, r.lost_scans, r.map_correlation,
              r.route_failed ? " (route FAILED)" : "");
  if (p.mode == botlab_test::SoakMode::kFullSlam)
    std::printf("scans mapped: %lld; the SLAM trajectory kept for trajectory.tum holds %ld kB (grows by design)\n",
                static_cast<long long>(r.scans_mapped), r.trajectory_kb);
  if (!json_path.empty()) {
    nlohmann::json j;
    j["mode"] = botlab_test::soak_mode_name(p.mode);
    j["minutes_simulated"] = p.minutes;
    j["scans_mapped"] = r.scans_mapped;
    j["trajectory_kb"] = r.trajectory_kb;
    j["scans"] = r.scans;
    j["laps"] = r.laps;
    j["mean_error_m"] = r.mean_error_m;
    j["max_error_m"] = r.max_error_m;
    j["lost_scans"] = r.lost_scans;
    j["map_correlation"] = r.map_correlation;
    j["route_failed"] = r.route_failed;
    for (const auto& m : r.minutes)
      j["per_minute"].push_back({{"minute", m.minute}, {"scans", m.scans}, {"mean_error_m", m.mean_error_m},
                                 {"max_error_m", m.max_error_m}, {"max_heading_error_rad", m.max_heading_error_rad}});
    for (const auto& m : r.memory)
      j["memory"].push_back({{"minute", m.minute}, {"vm_hwm_kb", m.vm_hwm_kb}, {"vm_rss_kb", m.vm_rss_kb}});
    std::ofstream(json_path) << j.dump(2) << "\n";
  }
  const bool ok = !r.route_failed && r.mean_error_m <= 0.03 && r.max_error_m <= 0.10;
  std::printf("%s: localization targets (mean <= 0.03 m, max <= 0.10 m), %s\n", ok ? "PASS" : "FAIL",
              botlab_test::soak_mode_name(p.mode));
  return ok ? 0 : 1;
}
