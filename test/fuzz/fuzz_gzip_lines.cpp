// libFuzzer target: GzipLineReader (the CARMEN importer's input) on a file of arbitrary bytes, gzip or
// not: it reads lines or throws std::runtime_error naming the file (corrupt or truncated gzip), no crash.
#include <stdexcept>
#include <string>

#include "fuzz_support.hpp"
#include "tools/gzip_lines.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = botlab::fuzz::write_scratch_file(data, size, ".gz");
  try {
    botlab::GzipLineReader reader(path);
    std::string line;
    long lines = 0;
    while (reader.next(&line)) {
      ++lines;
      FUZZ_CHECK(reader.line_number() == lines);
      FUZZ_CHECK(lines <= (1L << 26));
    }
  } catch (const std::runtime_error& e) {
    FUZZ_CHECK(std::string(e.what()).find(path) != std::string::npos);
  }
  return 0;
}
