#pragma once
// Shared by the libFuzzer targets: a property check that stops the run (libFuzzer and the replay test
// both report an abort as a failure) and message decoding as the project does it (decode_message).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "common/lcm_decode.hpp"

// A property every accepted input must have; a violation is a bug, so abort with the location.
#define FUZZ_CHECK(cond)                                                              \
  do {                                                                                \
    if (!(cond)) {                                                                    \
      std::fprintf(stderr, "%s:%d: FUZZ_CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                   \
    }                                                                                 \
  } while (0)

namespace botlab::fuzz {

// Decodes the fuzz input as Msg the way every project reader does; false when it is not a Msg.
template <class Msg>
bool decode(const uint8_t* data, size_t size, Msg* msg) {
  if (size > (1u << 24)) return false;  // far beyond any message; keeps the int length honest
  return decode_message(data, static_cast<int>(size), msg);
}

// For messages no reader checks beyond decoding: when the bytes hold one Msg (trailing bytes are ignored,
// as LCM does), it re-encodes within the input's size and to the same fingerprint and utime (16 bytes).
template <class Msg>
int check_round_trip(const uint8_t* data, size_t size) {
  Msg msg;
  if (!decode(data, size, &msg)) return 0;
  std::vector<uint8_t> again(static_cast<std::size_t>(msg.getEncodedSize()));
  FUZZ_CHECK(msg.encode(again.data(), 0, static_cast<int>(again.size())) == static_cast<int>(again.size()));
  FUZZ_CHECK(again.size() <= size);
  FUZZ_CHECK(std::memcmp(again.data(), data, 16) == 0);
  return 0;
}

// Writes the input to a scratch file (one per process: libFuzzer's -jobs run several; removed at exit)
// for readers that take a path. In /dev/shm when there is one: rewriting a file on a disk file system
// flushes it on every close (ext4), which makes the target 40 times slower.
inline const std::string& write_scratch_file(const uint8_t* data, size_t size, const char* suffix) {
  struct Scratch {
    std::string path;
    ~Scratch() { std::remove(path.c_str()); }
  };
  static const Scratch scratch{[suffix] {
    std::error_code ec;
    const std::filesystem::path dir =
        std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm")
                                                      : std::filesystem::temp_directory_path();
    return (dir / ("botlab_fuzz_" + std::to_string(::getpid()) + suffix)).string();
  }()};
  if (std::FILE* f = std::fopen(scratch.path.c_str(), "wb")) {
    if (size > 0) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return scratch.path;
}

}  // namespace botlab::fuzz
