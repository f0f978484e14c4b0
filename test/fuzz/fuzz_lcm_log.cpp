// libFuzzer target: LogReader on a file of arbitrary bytes, with typed handlers on the botlab channels
// (their entry checks run on whatever decodes). It must refuse bytes that hold no event near the start
// as not a log, end (no loop), never crash, and keep its stats consistent with the file size.
#include <memory>
#include <stdexcept>
#include <string>

#include <lcmtypes/odometry_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>

#include "common/lcm_convert.hpp"
#include "common/lcm_log.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = botlab::fuzz::write_scratch_file(data, size, ".log");
  std::unique_ptr<botlab::LogReader> opened;
  try {
    opened = std::make_unique<botlab::LogReader>(path);
  } catch (const std::runtime_error& e) {
    // Bytes with no possible event near the start are refused as not a log, by name.
    FUZZ_CHECK(std::string(e.what()).find("not an LCM log") != std::string::npos);
    return 0;
  }
  botlab::LogReader& reader = *opened;
  reader.set_warning_sink([](const std::string& w) { FUZZ_CHECK(!w.empty()); });
  int64_t raw_bytes = 0;
  reader.on_any([&](const std::string& channel, const void* bytes, int len, int64_t) {
    FUZZ_CHECK(!channel.empty() && bytes != nullptr && len >= 0);
    raw_bytes += len;
  });
  reader.on<lidar_t>("LIDAR", [](const lidar_t& msg, int64_t) {
    botlab::LaserScan scan;
    std::string error;
    if (botlab::scan_from_msg(msg, {}, &scan, &error)) FUZZ_CHECK(scan.size() == static_cast<size_t>(msg.num_ranges));
  });
  reader.on<odometry_t>("ODOMETRY", [](const odometry_t& msg, int64_t) { (void)botlab::timed_pose_from_msg(msg); });
  reader.on<pose_xyt_t>("TRUE_POSE", [](const pose_xyt_t& msg, int64_t) { (void)botlab::timed_pose_from_msg(msg); });
  const botlab::LogReadStats& st = reader.run();
  // Each event takes at least 29 bytes (sync, header, a one-character channel).
  FUZZ_CHECK(st.events * 29 <= static_cast<int64_t>(size));
  FUZZ_CHECK(raw_bytes <= static_cast<int64_t>(size));
  FUZZ_CHECK(st.dispatched + st.wrong_type + st.undecodable <= st.events);
  FUZZ_CHECK(st.skipped_bytes <= static_cast<int64_t>(size));
  FUZZ_CHECK(reader.progress() >= 0.0 && reader.progress() <= 1.0);
  return 0;
}
