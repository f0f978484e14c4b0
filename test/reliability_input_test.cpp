// Bad input gets a clear error and nothing is lost: map files, LCM logs, lidar
// messages and gzipped CARMEN files, each case through the project's one reader / entry check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <lcmtypes/lidar_t.hpp>
#include <lcmtypes/pose_xyt_t.hpp>
#include <zlib.h>

#include "common/lcm_convert.hpp"
#include "common/lcm_decode.hpp"
#include "common/lcm_log.hpp"
#include "slam/map_file.hpp"
#include "slam/occupancy_grid_msg.hpp"
#include "tools/gzip_lines.hpp"

using namespace botlab;

namespace {

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/reliability_" + name; }

std::string map_error(const std::string& text) {
  try {
    parse_map(text, "bad.map");
  } catch (const MapFileError& e) {
    return e.what();
  }
  return "";
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

pose_xyt_t pose_msg(int i) {
  pose_xyt_t p{};
  p.utime = i;
  p.x = static_cast<float>(i);
  return p;
}

// A log of n TRUE_POSE events with utime = x = i; returns its path.
std::string pose_log(const std::string& name, int n) {
  const std::string path = temp_path(name);
  LogWriter w(path);
  for (int i = 0; i < n; ++i) w.write("TRUE_POSE", 1000 + i, pose_msg(i));
  return path;
}

// Every event of pose_log has the same size: sync 4 + header 24 + "TRUE_POSE" 9 + message.
int pose_event_bytes() { return 4 + 24 + 9 + pose_xyt_t{}.getEncodedSize(); }

struct ReadResult {
  std::vector<int> xs;  // the x of each pose read
  std::vector<std::string> warnings;
  LogReadStats stats;
};

ReadResult read_poses(const std::string& path) {
  ReadResult r;
  LogReader reader(path);
  reader.set_warning_sink([&](const std::string& w) { r.warnings.push_back(w); });
  reader.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t& p, int64_t) { r.xs.push_back(static_cast<int>(p.x)); });
  r.stats = reader.run();
  return r;
}

lidar_t lidar(int n, int64_t utime, int64_t step_us) {
  lidar_t m{};
  m.utime = utime;
  m.num_ranges = n;
  for (int i = 0; i < n; ++i) {
    m.ranges.push_back(2.0f);
    m.thetas.push_back(static_cast<float>(2.0 * kPi * i / n));
    m.times.push_back(utime + i * step_us);
    m.intensities.push_back(0.0f);
  }
  return m;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

// ---------------------------------------------------------------- map files

TEST(MapFileInput, MissingFileNamesThePath) {
  try {
    load_map("/nonexistent/dir/arena.map");
    FAIL() << "no error";
  } catch (const MapFileError& e) {
    EXPECT_TRUE(contains(e.what(), "/nonexistent/dir/arena.map")) << e.what();
    EXPECT_TRUE(contains(e.what(), "cannot open")) << e.what();
  }
}

TEST(MapFileInput, EmptyFile) {
  const std::string path = temp_path("empty.map");
  write_bytes(path, "");
  try {
    load_map(path);
    FAIL() << "no error";
  } catch (const MapFileError& e) {
    EXPECT_TRUE(contains(e.what(), path + ":1: empty map file")) << e.what();
  }
  EXPECT_TRUE(contains(map_error(" \n\t\n"), "empty map file"));
}

TEST(MapFileInput, BadHeaders) {
  EXPECT_TRUE(contains(map_error("0 0 abc 2 0.05\n1 1\n1 1\n"), "bad.map:1: not a map file: bad header: width is not a number ('abc')"));
  EXPECT_TRUE(contains(map_error("0 0 2 2\n1 1\n1 1\n"), "bad.map:1: not a map file: bad header: missing meters_per_cell"));
  EXPECT_TRUE(contains(map_error("0 0 2 2 0.05 7\n1 1\n1 1\n"), "found more"));
  EXPECT_TRUE(contains(map_error("0 0 2.5 2 0.05\n"), "must be integers"));
  EXPECT_TRUE(contains(map_error("nan 0 2 2 0.05\n"), "origin_x is not a number"));
  EXPECT_TRUE(contains(map_error("0 0 2 2 inf\n"), "meters_per_cell is not a number"));
  EXPECT_TRUE(contains(map_error("0 0 2 2 0\n1 1\n1 1\n"), "meters_per_cell must be in (0, 100]"));
  EXPECT_TRUE(contains(map_error("0 0 2 2 -0.05\n1 1\n1 1\n"), "meters_per_cell must be in (0, 100]"));
}

TEST(MapFileInput, ZeroAndNegativeSizes) {
  EXPECT_TRUE(contains(map_error("0 0 0 5 0.05\n"), "bad.map:1: bad header: size 0 x 5 is not positive"));
  EXPECT_TRUE(contains(map_error("0 0 5 -3 0.05\n"), "size 5 x -3 is not positive"));
  EXPECT_TRUE(contains(map_error("0 0 -1e30 5 0.05\n"), "is not positive"));  // no undefined conversion
}

TEST(MapFileInput, AbsurdSizeIsRefusedAtTheHeader) {
  // 20001 x 20001 would be 400 MB of cells: refused on line 1, before anything is allocated.
  const std::string e = map_error("0 0 20001 20001 0.05\n0 0 0\n");
  EXPECT_TRUE(contains(e, "bad.map:1: bad header: size 20001 x 20001 exceeds the limit of 20000")) << e;
  EXPECT_TRUE(contains(e, "refused before allocating")) << e;
  EXPECT_TRUE(contains(map_error("0 0 1e30 1e30 0.05\n"), "size 1e+30 x 1e+30 exceeds the limit"));
  EXPECT_TRUE(contains(map_error("0 0 3 20001 0.05\n"), "exceeds the limit"));
}

TEST(MapFileInput, HugeButAllowedHeaderWithATinyBodyIsRefusedBeforeAllocating) {
  // 20000 x 20000 is allowed, but 3 cells of text cannot fill it: the count is checked against the
  // text before the 400 MB grid would be made, and the message counts what is there.
  const std::string e = map_error("0 0 20000 20000 0.05\n1 2 3\n");
  EXPECT_TRUE(contains(e, "too few cells: expected 400000000, found 3")) << e;
}

TEST(MapFileInput, TooFewAndTooManyCells) {
  EXPECT_TRUE(contains(map_error("0 0 3 2 0.05\n1 2 3\n4 5\n"), "too few cells: expected 6, found 5"));
  EXPECT_TRUE(contains(map_error("0 0 3 2 0.05\n1 2 3\n4 5 6\n7\n"), "more cells than width x height = 6"));
}

TEST(MapFileInput, VerticalTabsAndFormFeedsAreSpaceNotAHang) {
  // Found by fuzz_map_file: the cell count before allocating looped forever on a '\v'.
  EXPECT_TRUE(contains(map_error("0 0 10 10 0.05\n1\v2 3\f4\n"), "too few cells: expected 100, found 4"));
  const OccupancyGrid g = parse_map("0\v0 2 1\f0.05\n1\v2\n", "vt.map");
  EXPECT_EQ(g(1, 0), 2);
}

TEST(MapFileInput, NonNumericCellsNameTheLineAndToken) {
  EXPECT_TRUE(contains(map_error("0 0 3 2 0.05\n1 2 3\n4 x 6\n"), "bad.map:3: cell 4 is not an integer ('x')"));
  EXPECT_TRUE(contains(map_error("0 0 2 1 0.05\n1 2.5\n"), "cell 1 is not an integer ('2.5')"));
  EXPECT_TRUE(contains(map_error("0 0 2 1 0.05\n1 --\n"), "is not an integer"));
}

TEST(MapFileInput, ValuesOutsideTheInt8Range) {
  EXPECT_TRUE(contains(map_error("0 0 2 1 0.05\n128 0\n"), "bad.map:2: cell 0 value 128 is outside [-128, 127]"));
  EXPECT_TRUE(contains(map_error("0 0 2 1 0.05\n0 -129\n"), "cell 1 value -129 is outside [-128, 127]"));
  EXPECT_TRUE(contains(map_error("0 0 2 1 0.05\n0 99999999999999999999999\n"), "is outside [-128, 127]"));
  // The ends of the range are accepted; -128 is read as -127 (log-odds are symmetric).
  const OccupancyGrid g = parse_map("0 0 2 1 0.05\n-128 127\n", "ok.map");
  EXPECT_EQ(g(0, 0), -127);
  EXPECT_EQ(g(1, 0), 127);
}

// ---------------------------------------------------------------- LCM logs

TEST(LogInput, MissingFileNamesThePath) {
  try {
    LogReader r("/nonexistent/dir/run.log");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), "/nonexistent/dir/run.log")) << e.what();
  }
}

TEST(LogInput, EmptyFileHasNoEvents) {
  const std::string path = temp_path("empty.log");
  write_bytes(path, "");
  const ReadResult r = read_poses(path);
  EXPECT_EQ(r.stats.events, 0);
  EXPECT_FALSE(r.stats.truncated);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(LogInput, TruncatedMidEventKeepsEveryCompleteEvent) {
  const std::string full = read_bytes(pose_log("trunc_src.log", 6));
  const int ev = pose_event_bytes();
  ASSERT_EQ(static_cast<int>(full.size()), 6 * ev);
  // Cut inside the last event's body, inside its header, and just after its sync word.
  for (int keep : {5 * ev + ev - 3, 5 * ev + 10, 5 * ev + 4}) {
    const std::string path = temp_path("trunc.log");
    write_bytes(path, full.substr(0, keep));
    const ReadResult r = read_poses(path);
    EXPECT_EQ(r.xs, (std::vector<int>{0, 1, 2, 3, 4})) << keep;
    EXPECT_TRUE(r.stats.truncated) << keep;
    ASSERT_EQ(r.warnings.size(), 1u) << keep;
    EXPECT_TRUE(contains(r.warnings[0], "ends in the middle of an event at byte " + std::to_string(5 * ev)))
        << r.warnings[0];
  }
}

TEST(LogInput, CorruptEventHeaderInTheMiddleLosesOnlyThatEvent) {
  const std::string src = read_bytes(pose_log("corrupt_src.log", 20));
  const int ev = pose_event_bytes();
  // Event 7's channel length (bytes 20..23 of the event) and event 12's data length (24..27) made absurd.
  std::string bytes = src;
  for (int i = 0; i < 4; ++i) bytes[7 * ev + 20 + i] = '\xff';
  bytes[12 * ev + 24] = '\x7f';
  const std::string path = temp_path("corrupt.log");
  write_bytes(path, bytes);
  const ReadResult r = read_poses(path);
  std::vector<int> expected;
  for (int i = 0; i < 20; ++i)
    if (i != 7 && i != 12) expected.push_back(i);
  EXPECT_EQ(r.xs, expected);
  EXPECT_EQ(r.stats.resyncs, 2);
  EXPECT_EQ(r.stats.skipped_bytes, 2 * ev);
  EXPECT_FALSE(r.stats.truncated);
  ASSERT_EQ(r.warnings.size(), 1u);  // one warning, the rest counted
  EXPECT_TRUE(contains(r.warnings[0], "corrupt data: skipped " + std::to_string(ev) + " bytes")) << r.warnings[0];
}

TEST(LogInput, GarbageBetweenEventsIsSkipped) {
  const std::string src = read_bytes(pose_log("garbage_src.log", 4));
  const int ev = pose_event_bytes();
  const std::string garbage(100, '\xed');  // the sync word's first byte, repeated
  const std::string path = temp_path("garbage.log");
  write_bytes(path, garbage + src.substr(0, 2 * ev) + garbage + src.substr(2 * ev));
  const ReadResult r = read_poses(path);
  EXPECT_EQ(r.xs, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(r.stats.skipped_bytes, 200);
  EXPECT_FALSE(r.stats.truncated);
}

TEST(LogInput, CorruptMessageBodyIsSkippedNotDecodedAsGarbage) {
  const std::string src = read_bytes(pose_log("body_src.log", 5));
  const int ev = pose_event_bytes();
  std::string bytes = src;
  bytes[2 * ev + 4 + 24 + 9 + 2] ^= 0x5a;  // inside event 2's fingerprint
  const std::string path = temp_path("body.log");
  write_bytes(path, bytes);
  const ReadResult r = read_poses(path);
  EXPECT_EQ(r.xs, (std::vector<int>{0, 1, 3, 4}));
  EXPECT_EQ(r.stats.wrong_type, 1);
  EXPECT_EQ(r.warnings.size(), 1u);
}

TEST(LogInput, RandomBytesEndWithoutCrashOrLoop) {
  std::mt19937 rng(9);
  const std::string src = read_bytes(pose_log("random_src.log", 50));
  for (int trial = 0; trial < 20; ++trial) {
    std::string bytes = src;
    std::uniform_int_distribution<size_t> pos(0, bytes.size() - 1);
    for (int k = 0; k < 1 + trial * 5; ++k) bytes[pos(rng)] = static_cast<char>(rng());
    const std::string path = temp_path("random.log");
    write_bytes(path, bytes);
    const ReadResult r = read_poses(path);
    EXPECT_LE(r.stats.events, 50 + 1) << trial;
    EXPECT_LE(static_cast<int>(r.xs.size()), 50) << trial;
  }
  // Pure noise, and a file of nothing but sync words.
  std::string noise(5000, 0);
  for (auto& c : noise) c = static_cast<char>(rng());
  std::string syncs;
  for (int i = 0; i < 500; ++i) syncs += std::string("\xed\xa1\xda\x01", 4);
  // Neither holds a possible event: refused as not a log, before any reading.
  for (const std::string* b : {&noise, &syncs}) {
    const std::string path = temp_path("noise.log");
    write_bytes(path, *b);
    try {
      read_poses(path);
      ADD_FAILURE() << "accepted as a log";
    } catch (const std::runtime_error& e) {
      EXPECT_TRUE(contains(e.what(), "not an LCM log")) << e.what();
    }
  }
}

TEST(LogInput, UnknownChannelsAreCountedAndIgnoredSilently) {
  const std::string path = temp_path("unknown.log");
  {
    LogWriter w(path);
    w.write("TRUE_POSE", 1, pose_msg(1));
    w.write("SOME_OTHER_ROBOT_TOPIC", 2, pose_msg(2));
    w.write("x", 3, pose_msg(3));
    w.write("TRUE_POSE", 4, pose_msg(4));
  }
  const ReadResult r = read_poses(path);
  EXPECT_EQ(r.xs, (std::vector<int>{1, 4}));
  EXPECT_EQ(r.stats.events, 4);
  EXPECT_EQ(r.stats.dispatched, 2);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(LogInput, ChannelOfAnotherFingerprintIsSkippedWithOneWarning) {
  const std::string path = temp_path("wrongtype.log");
  {
    LogWriter w(path);
    for (int i = 0; i < 5; ++i) {
      w.write("LIDAR", i, pose_msg(i));  // a pose where a scan belongs
      w.write("TRUE_POSE", i, pose_msg(i));
    }
  }
  LogReader reader(path);
  std::vector<std::string> warnings;
  reader.set_warning_sink([&](const std::string& w) { warnings.push_back(w); });
  int scans = 0, poses = 0;
  reader.on<lidar_t>("LIDAR", [&](const lidar_t&, int64_t) { ++scans; });
  reader.on<pose_xyt_t>("TRUE_POSE", [&](const pose_xyt_t&, int64_t) { ++poses; });
  const LogReadStats& st = reader.run();
  EXPECT_EQ(scans, 0);
  EXPECT_EQ(poses, 5);
  EXPECT_EQ(st.wrong_type, 5);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(contains(warnings[0], "channel LIDAR carries a type whose fingerprint is not lidar_t's")) << warnings[0];
}

TEST(LogInput, ScanWithANegativeBeamCountIsSkippedNotThrown) {
  // lcm-gen's decode would throw std::length_error here (it resizes before checking); the reader must not.
  lidar_t m = lidar(4, 100, 1000);
  std::vector<uint8_t> buf(m.getEncodedSize());
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  for (int i = 0; i < 4; ++i) buf[16 + i] = 0xff;  // num_ranges = -1
  const std::string path = temp_path("negative_beams.log");
  {
    LogWriter w(path);
    w.write_raw("LIDAR", 1, buf.data(), static_cast<int>(buf.size()));
    w.write("LIDAR", 2, lidar(4, 200, 1000));
  }
  LogReader reader(path);
  std::vector<std::string> warnings;
  reader.set_warning_sink([&](const std::string& w) { warnings.push_back(w); });
  std::vector<int64_t> utimes;
  reader.on<lidar_t>("LIDAR", [&](const lidar_t& s, int64_t) { utimes.push_back(s.utime); });
  EXPECT_NO_THROW(reader.run());
  EXPECT_EQ(utimes, (std::vector<int64_t>{200}));
  EXPECT_EQ(reader.stats().undecodable, 1);
  EXPECT_EQ(warnings.size(), 1u);
}

// ---------------------------------------------------------------- lidar messages

TEST(ScanInput, ZeroOrNegativeBeamCountIsRefused) {
  for (int n : {0, -1, -1000}) {
    lidar_t m = lidar(3, 100, 1000);
    m.num_ranges = n;
    LaserScan s;
    std::string err;
    EXPECT_FALSE(scan_from_msg(m, {}, &s, &err)) << n;
    EXPECT_TRUE(contains(err, "num_ranges is " + std::to_string(n))) << err;
  }
}

TEST(ScanInput, NanAndInfiniteRangesAndAnglesBecomeNoReturns) {
  lidar_t m = lidar(8, 1000000, 2000);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  m.ranges[1] = nan;
  m.ranges[2] = inf;
  m.ranges[3] = -inf;
  m.ranges[4] = -1.0f;
  m.thetas[5] = nan;
  m.thetas[6] = inf;
  LaserScan s;
  ASSERT_TRUE(scan_from_msg(m, {}, &s, nullptr));
  const std::vector<float> expected{2, 0, 0, 0, 0, 0, 0, 2};
  EXPECT_EQ(s.ranges, expected);
  for (float th : s.thetas) EXPECT_TRUE(std::isfinite(th));
}

TEST(ScanInput, AllBeamsMissingIsAScanWithNoReturns) {
  lidar_t m = lidar(6, 1000000, 2000);
  m.ranges = {0.0f, std::nanf(""), 100.0f, 0.01f, -3.0f, std::numeric_limits<float>::infinity()};
  LaserScan s;
  std::string err;
  ASSERT_TRUE(scan_from_msg(m, {}, &s, &err)) << err;
  ASSERT_EQ(s.size(), 6u);
  for (float r : s.ranges) EXPECT_EQ(r, 0.0f);
}

TEST(ScanInput, TimesOutOfOrderAreRespreadOverThePeriod) {
  lidar_t m = lidar(10, 1000000, 20000);
  std::swap(m.times[3], m.times[6]);
  LaserScan s;
  ASSERT_TRUE(scan_from_msg(m, {}, &s, nullptr));
  EXPECT_EQ(s.times.front(), 1000000);
  EXPECT_EQ(s.times.back(), 1200000);
  for (size_t i = 1; i < s.size(); ++i) EXPECT_GT(s.times[i], s.times[i - 1]);
}

TEST(ScanInput, TimesFromAnotherClockAreMovedOntoUtimeKeepingTheirSpacing) {
  // A sensor clock 10^9 us (1000 s) away from utime, in either direction.
  for (int64_t offset : {int64_t{1000000000}, int64_t{-1000000000}}) {
    lidar_t m = lidar(100, 5000000000, 2000);
    for (auto& t : m.times) t += offset;
    LaserScan s;
    ASSERT_TRUE(scan_from_msg(m, {}, &s, nullptr));
    EXPECT_EQ(s.times.front(), 5000000000);
    EXPECT_EQ(s.times.back(), 5000000000 + 99 * 2000);
  }
  // Within the tolerance (a driver that stamps utime at the end of the revolution) nothing moves.
  lidar_t m = lidar(100, 5000000000, 2000);
  for (auto& t : m.times) t -= 200000;
  LaserScan s;
  ASSERT_TRUE(scan_from_msg(m, {}, &s, nullptr));
  EXPECT_EQ(s.times.front(), 5000000000 - 200000);
}

TEST(ScanInput, ExtremeTimesNeitherOverflowNorPassThrough) {
  lidar_t m = lidar(3, 1000000, 1000);
  m.times = {std::numeric_limits<int64_t>::min(), 0, std::numeric_limits<int64_t>::max()};
  LaserScan s;
  ScanImportParams full_turn;
  full_turn.min_revolution_span_rad = 0.0;  // three beams stand for a whole revolution here
  ASSERT_TRUE(scan_from_msg(m, full_turn, &s, nullptr));  // span "overflows": respread over the period
  EXPECT_EQ(s.times.front(), 1000000);
  EXPECT_EQ(s.times.back(), 1200000);
  m.utime = std::numeric_limits<int64_t>::max();
  std::string err;
  EXPECT_FALSE(scan_from_msg(m, {}, &s, &err));
  EXPECT_TRUE(contains(err, "utime")) << err;
}

TEST(ScanInput, BytesWithAHugeBeamCountDecodeToNothing) {
  lidar_t m = lidar(2, 100, 1000);
  std::vector<uint8_t> buf(m.getEncodedSize());
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  buf[16] = 0x10;  // num_ranges = 0x10000002: 5 GB of arrays announced by a 60-byte message
  lidar_t out;
  EXPECT_FALSE(decode_message(buf.data(), static_cast<int>(buf.size()), &out));
}

// ---------------------------------------------------------------- occupancy grid messages

TEST(GridMessageInput, UnusableCellSizesAreRefused) {
  occupancy_grid_t m{};
  m.width = 2;
  m.height = 1;
  m.num_cells = 2;
  m.cells = {0, 5};
  m.meters_per_cell = 0.05f;
  OccupancyGrid g;
  std::string err;
  ASSERT_TRUE(grid_from_msg(m, &g, &err)) << err;
  // inf passed the old "> 0" check; 1e-9 rounded to 0 m (a division by zero in every index conversion).
  for (float bad : {std::numeric_limits<float>::infinity(), std::nanf(""), 1e-9f, 0.0f, -0.05f, 1000.0f}) {
    m.meters_per_cell = bad;
    EXPECT_FALSE(grid_from_msg(m, &g, &err)) << bad;
    EXPECT_TRUE(contains(err, "meters_per_cell")) << err;
  }
  m.meters_per_cell = 0.05f;
  m.origin_x = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(grid_from_msg(m, &g, &err));
  EXPECT_TRUE(contains(err, "origin")) << err;
}

// CARMEN files come gzipped (intel-corrected.log.gz): bytes corrupted inside the compressed stream end
// the read with an error naming the file and the line reached (the importer then fails instead of
// writing a partial log). The lines before the damage come out intact. gzip can only notice corruption
// at an invalid code or at the CRC check at the end of the stream, so the lines decompressed between the
// damage and that point may be garbage: the error is what tells the caller not to use them. Truncation
// is tested beside the reader (GzipLineReader).
TEST(CarmenInput, CorruptGzipBytesEndTheReadWithAnErrorNamingTheFile) {
  const int n = 20000;
  std::string text;
  for (int i = 0; i < n; ++i) text += "ODOM " + std::to_string(i) + " 0 0 0 0 0 " + std::to_string(i) + " h 1\n";
  const std::string gz = temp_path("corrupt.clf.gz");
  gzFile f = gzopen(gz.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
  gzclose(f);
  std::string bytes = read_bytes(gz);
  ASSERT_GT(bytes.size(), 1000u);
  for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
  write_bytes(gz, bytes);
  GzipLineReader r(gz);
  std::string line;
  long lines = 0, intact = 0;
  bool error = false;
  try {
    while (r.next(&line)) {
      if (intact == lines && line.rfind("ODOM " + std::to_string(lines) + " ", 0) == 0) ++intact;
      ++lines;
    }
  } catch (const std::runtime_error& e) {
    error = true;
    EXPECT_NE(std::string(e.what()).find(gz + ":"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gzip"), std::string::npos) << e.what();
  }
  std::printf("corrupt gzip: %ld lines read before the error, the first %ld intact (of %d written)\n", lines,
              intact, n);
  EXPECT_TRUE(error) << "corrupt gzip bytes read as " << lines << " lines without an error";
  EXPECT_GT(intact, n / 4) << "the lines before the damage";
  EXPECT_LT(intact, n);
}
