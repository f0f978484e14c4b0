// libFuzzer target: the CARMEN importer (carmen2lcm's CarmenImporter) on arbitrary text, one line at a
// time, into an LCM log; then every scan it wrote must pass the LIDAR entry check (scan_from_msg).
#include <string>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "fuzz_support.hpp"
#include "tools/carmen_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string& path = botlab::fuzz::write_scratch_file(nullptr, 0, ".carmen.log");
  botlab::CarmenImportStats stats;
  {
    botlab::LogWriter out(path);
    botlab::CarmenImportOptions options;
    botlab::CarmenImporter importer(options, out);
    size_t start = 0;
    int line = 0;
    while (start <= text.size()) {
      size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      importer.add_line(text.substr(start, end - start), "fuzz.clf:" + std::to_string(++line));
      start = end + 1;
    }
    stats = importer.stats();
  }
  botlab::LogReader reader(path);
  int64_t scans = 0;
  reader.on<lidar_t>("LIDAR", [&](const lidar_t& msg, int64_t) {
    ++scans;
    botlab::LaserScan scan;
    std::string error;
    FUZZ_CHECK(botlab::scan_from_msg(msg, {}, &scan, &error));
  });
  const auto& st = reader.run();
  FUZZ_CHECK(!st.truncated && st.resyncs == 0);
  FUZZ_CHECK(scans == stats.scans);
  return 0;
}
