// libFuzzer target: the A* poses-file reader (parse_poses) on arbitrary text. It never throws; every
// problem names the input and a line, and every query comes from a line of the text.
#include <algorithm>
#include <cmath>
#include <string>

#include "fuzz_support.hpp"
#include "planning/astar_cases.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const botlab::PosesFile f = botlab::parse_poses(text, "fuzz_poses.txt");
  const long lines = static_cast<long>(std::count(text.begin(), text.end(), '\n')) + 1;
  FUZZ_CHECK(static_cast<long>(f.queries.size()) <= lines);
  for (const auto& q : f.queries) {
    FUZZ_CHECK(q.line >= 2 && q.line <= lines);
    FUZZ_CHECK(std::isfinite(q.start_x) && std::isfinite(q.start_y) && std::isfinite(q.goal_x) &&
               std::isfinite(q.goal_y));
  }
  for (const auto& p : f.problems) FUZZ_CHECK(p.rfind("fuzz_poses.txt:", 0) == 0);
  return 0;
}
