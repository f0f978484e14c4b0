// log_info LOG: what an LCM log holds (channels, message types, counts, rates, duration, first/last
// time); --check decodes every message of the named channels as its type and reports mismatches.
#include <cstdio>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/channels.hpp"
#include "common/lcm_log.hpp"
#include "tools/log_summary.hpp"
#include "tools/message_types.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Summarise an LCM log: channels, types, counts, rates, duration, first/last time"};
  std::string path;
  bool check = false, json = false;
  botlab::ChannelNames names;
  app.add_option("log", path, "LCM log file")->required();
  app.add_flag("--check", check,
               "decode every message of the known channels (names from the channel flags) as its type; "
               "exit status 2 when some do not");
  app.footer("Exit status: 0 ok, 1 unreadable or empty log, 2 --check found mismatches.");
  app.add_flag("--json", json, "print the summary as JSON");
  botlab::add_channel_flags(app, names);
  CLI11_PARSE(app, argc, argv);

  try {
    botlab::LogReader reader(path);
    std::string truncation;
    std::vector<std::string> warnings;
    reader.set_warning_sink([&](const std::string& w) {
      if (w.find("ends in the middle") != std::string::npos) {
        truncation = w;
      } else {
        warnings.push_back(w);
      }
    });
    std::map<std::string, std::string> expected;
    if (check) {
      expected = botlab::channel_types(names);
      expected.emplace("RPLIDAR_LASER", "lidar_t");  // older botlab logs' lidar channel
    }
    botlab::LogSummarizer summarizer(expected);
    reader.on_any([&](const std::string& ch, const void* data, int len, int64_t ts) { summarizer.add(ch, data, len, ts); });
    const botlab::LogReadStats& st = reader.run();
    botlab::LogSummary s = summarizer.summary();
    s.path = path;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f != nullptr) {
      std::fseek(f, 0, SEEK_END);
      s.file_bytes = std::ftell(f);
      std::fclose(f);
    }
    s.truncated = st.truncated;
    s.truncation = truncation;
    s.skipped_bytes = st.skipped_bytes;
    s.warnings = warnings;
    std::cout << (json ? botlab::summary_json(s) + "\n" : botlab::format_summary(s));
    if (s.events == 0) {
      std::cerr << "log_info: " << path << ": no LCM events found (not an LCM log?)\n";
      return 1;
    }
    return check && s.check_failures() > 0 ? 2 : 0;
  } catch (const std::exception& e) {
    std::cerr << "log_info: " << e.what() << "\n";
    return 1;
  }
}
