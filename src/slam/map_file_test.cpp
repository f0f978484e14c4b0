#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <utility>

#include "slam/map_file.hpp"

using namespace botlab;

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_map(text, "test.map");
  } catch (const MapFileError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MapFile, RoundTrip) {
  OccupancyGrid g(GridGeometry{-1.5, 2.25, 0.05, 5, 3});
  for (size_t i = 0; i < g.num_cells(); ++i) g.cells()[i] = static_cast<int8_t>(i * 17 % 255 - 127);
  const std::string path = ::testing::TempDir() + "/rt.map";
  save_map(path, g);
  EXPECT_TRUE(load_map(path) == g);
}

TEST(MapFile, RowZeroIsLowestY) {
  const auto g = parse_map("0 0 2 2 1\n1 2\n3 4\n", "t");
  EXPECT_EQ(g(0, 0), 1);
  EXPECT_EQ(g(1, 0), 2);
  EXPECT_EQ(g(0, 1), 3);
}

TEST(MapFile, RejectsBadFilesWithTheReason) {
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
  EXPECT_NE(error_of("0 0 2\n").find("bad header"), std::string::npos);
  EXPECT_NE(error_of("0 0 x 2 0.05\n").find("width is not a number"), std::string::npos);
  EXPECT_NE(error_of("0 0 -2 2 0.05\n").find("not positive"), std::string::npos);
  EXPECT_NE(error_of("0 0 0 2 0.05\n").find("not positive"), std::string::npos);
  EXPECT_NE(error_of("0 0 100000 100000 0.05\n1\n").find("exceeds the limit"), std::string::npos);
  EXPECT_NE(error_of("0 0 2 2 0\n1 2 3 4\n").find("meters_per_cell"), std::string::npos);
  EXPECT_NE(error_of("0 0 2 2 1\n1 2\n3\n").find("too few cells"), std::string::npos);
  EXPECT_NE(error_of("0 0 2 2 1\n1 2\n3 a\n").find("test.map:3: cell 3 is not an integer"), std::string::npos);
  EXPECT_NE(error_of("0 0 2 2 1\n1 2\n3 200\n").find("outside [-128, 127]"), std::string::npos);
  EXPECT_NE(error_of("0 0 2 2 1\n1 2\n3 4 5\n").find("more cells"), std::string::npos);
  EXPECT_EQ(error_of("0 0 2 2 1\n1 2\n3 -128\n"), "");
}

// A log, an image or a README given where a map belongs: the message says so, names the file and line,
// and quotes no more than a short excerpt with every unprintable byte escaped.
TEST(MapFile, AFileOfAnotherKindIsNotAMapFile) {
  const std::string dir = ::testing::TempDir();
  const std::string log = dir + "/like_a_log.map";
  std::ofstream(log, std::ios::binary) << std::string("\xed\xa1\xda\x01\0\0\0\0\0\0\0\x05TRUE_POSE", 21);
  const std::string high = dir + "/high_bytes.map";
  std::ofstream(high, std::ios::binary) << std::string(1000, '\xff') << "\n";
  const std::string readme = dir + "/README.md";
  std::ofstream(readme) << "# botlab\n\nA suite of programs.\n";
  using Case = std::pair<std::string, std::string>;  // the file, a detail its message must give
  for (const auto& [path, detail] : {Case{log, "not a text file (byte 0x01 at offset 3)"},
                                     Case{high, "origin_x is not a number ('\\xff\\xff"},
                                     Case{readme, "origin_x is not a number ('#')"}}) {
    try {
      load_map(path);
      ADD_FAILURE() << path << " read as a map";
    } catch (const MapFileError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ":1: not a map file: ", 0), 0u) << what;
      EXPECT_NE(what.find(detail), std::string::npos) << what;
      EXPECT_LT(what.size(), path.size() + 120) << what;
      for (const char ch : what) EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << "unprintable byte in: " << what;
    }
  }
}

TEST(MapFile, ALongBadCellIsQuotedShort) {
  const std::string e = error_of("0 0 2 1 1\n1 " + std::string(100000, 'z') + "\n");
  EXPECT_NE(e.find("test.map:2: cell 1 is not an integer ('zzzz"), std::string::npos) << e.substr(0, 200);
  EXPECT_LT(e.size(), 100u) << e.substr(0, 200);
  const std::string big = error_of("0 0 2 1 1\n1 " + std::string(5000, '9') + "\n");
  EXPECT_NE(big.find("is outside [-128, 127]"), std::string::npos) << big.substr(0, 200);
  EXPECT_LT(big.size(), 100u) << big.substr(0, 200);
}

TEST(MapFile, MissingFileIsNamed) {
  try {
    load_map("/no/such.map");
    FAIL();
  } catch (const MapFileError& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such.map"), std::string::npos);
  }
}

TEST(MapFile, ReadsEveryCourseMap) {
  const std::filesystem::path shared(BOTLAB_SHARED_DIR "/botlab");
  if (!std::filesystem::exists(shared)) GTEST_SKIP() << "no ../shared/botlab";
  int n = 0;
  for (const auto& sub : {"maps", "astar"}) {
    for (const auto& e : std::filesystem::directory_iterator(shared / sub)) {
      if (e.path().extension() != ".map") continue;
      const auto g = load_map(e.path().string());
      EXPECT_GT(g.num_cells(), 0u) << e.path();
      ++n;
    }
  }
  EXPECT_GE(n, 10);
}
