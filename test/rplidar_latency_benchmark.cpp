// Latency of rplidar_driver: from the emulator's write of a revolution's last sample to the lidar_t
// arriving on LCM (ttl=0, port 7911), in both scan modes; the baseline is LCM alone (a lidar_t of the
// same size published and received by this process), measured in the same run. A revolution is
// complete only when the next one's first sample arrives, so one sample period (0.5 ms at the A1's
// 2 kHz) is part of the first figure (A); in express mode a capsule waits for the next (32 samples).
// The second figure (B) starts at the bytes that complete the revolution for the host.
//
//   rplidar_latency_benchmark [--seconds S] [--rate HZ]
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <CLI/CLI.hpp>

#include "rplidar_emulator.hpp"
#include "latency_quantile.hpp"
#include "rplidar_test_util.hpp"

using namespace rplidar_test;
using namespace std::chrono_literals;

namespace {

struct Row {
  std::string what;
  std::vector<double> ms;         // from the revolution's last sample's bytes
  std::vector<double> closed_ms;  // from the bytes that complete it (see SentRevolution::closed)
};

Row driver_latency(const std::string& mode, const std::vector<rplidar_emu::EmuRevolution>& revs, double seconds,
                   const std::string& url, const std::string& dir) {
  Row row{"rplidar_driver --mode " + mode, {}, {}};
  rplidar_emu::EmulatorConfig cfg;
  cfg.link_path = dir + "/ttyFAKE_" + mode;
  rplidar_emu::Emulator emu(cfg, revs);
  std::string err;
  if (!emu.start(&err)) {
    std::fprintf(stderr, "emulator: %s\n", err.c_str());
    return row;
  }
  LidarCollector lidar(url, "LIDAR");
  botlab_test::ChildProcess driver({botlab_test::bin_path("rplidar_driver"), "--port", cfg.link_path, "--mode", mode,
                                    "--lcm-url", url},
                                   {}, dir + "/driver_" + mode + ".txt");
  lidar.wait_for(2, 20s);
  const std::size_t skip = lidar.count();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  driver.stop();
  const auto sent = emu.sent();
  const auto got = lidar.all();
  const Tolerance tol = mode == "scan" ? standard_tolerance() : express_tolerance();
  for (std::size_t j = skip; j < got.size(); ++j) {
    const int k = match_index(got[j].msg, revs, tol);
    if (k < 0) continue;
    // The latest time this revolution was sent before the message came.
    for (auto s = sent.rbegin(); s != sent.rend(); ++s) {
      if (s->index == k && s->last_byte <= got[j].at) {
        row.ms.push_back(1e3 * std::chrono::duration<double>(got[j].at - s->last_byte).count());
        if (s->closed != std::chrono::steady_clock::time_point{} && s->closed <= got[j].at)
          row.closed_ms.push_back(1e3 * std::chrono::duration<double>(got[j].at - s->closed).count());
        break;
      }
    }
  }
  return row;
}

Row lcm_baseline(const lidar_t& msg, int count, const std::string& url) {
  Row row{"LCM alone (baseline)", {}, {}};
  LidarCollector lidar(url, "LIDAR_BASELINE");
  lcm::LCM lcm(url);
  for (int i = 0; i < count; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    lcm.publish("LIDAR_BASELINE", &msg);
    if (!lidar.wait_for(static_cast<std::size_t>(i + 1), 2s)) break;
    row.ms.push_back(1e3 * std::chrono::duration<double>(lidar.all().back().at - t0).count());
    row.closed_ms.push_back(row.ms.back());
    std::this_thread::sleep_for(20ms);
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rplidar_latency_benchmark: last byte of a revolution -> its lidar_t on LCM"};
  double seconds = 10.0, rate = 10.0;
  app.add_option("--seconds", seconds, "measuring time per mode")->capture_default_str();
  app.add_option("--rate", rate, "revolutions per second")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const std::string url = "udpm://239.255.76.67:7911?ttl=0";
  const std::string dir = std::filesystem::temp_directory_path().string() + "/rplidar_latency_benchmark_" +
                          std::to_string(::getpid());
  std::filesystem::create_directories(dir);

  const LogScans scans = read_scans(source_log(), 20);
  std::vector<rplidar_emu::EmuRevolution> revs;
  for (const auto& m : scans.scans) revs.push_back(revolution_of(m, 1.0 / rate));
  if (revs.empty()) {
    std::fprintf(stderr, "no scans in %s\n", source_log().c_str());
    return 1;
  }
  std::printf("source: %s, %zu revolutions of ~%zu beams at %.1f Hz, %.0f s per mode\n", source_log().c_str(),
              revs.size(), revs[0].beams.size(), rate, seconds);
  std::vector<Row> rows;
  rows.push_back(lcm_baseline(scans.scans[0], 100, url));
  rows.push_back(driver_latency("scan", revs, seconds, url, dir));
  rows.push_back(driver_latency("express", revs, seconds, url, dir));
  const double base = quantile(rows[0].ms, 0.5);
  std::printf("\nfrom the revolution's last sample (A) / from the bytes that complete it (B), ms\n");
  std::printf("%-30s %5s %9s %9s %9s %9s %9s %9s %11s\n", "path", "n", "A_median", "A_p99", "A_max", "B_median",
              "B_p99", "B_max", "B_med/base");
  for (const Row& r : rows)
    std::printf("%-30s %5zu %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %11.1f\n", r.what.c_str(), r.ms.size(),
                quantile(r.ms, 0.5), quantile(r.ms, 0.99), quantile(r.ms, 1.0), quantile(r.closed_ms, 0.5),
                quantile(r.closed_ms, 0.99), quantile(r.closed_ms, 1.0), quantile(r.closed_ms, 0.5) / base);
  std::printf("\ntarget: B median and p99 < 5 ms\n");
  return 0;
}
