// Readers against inputs that are not what they claim (DESIGN.md: inputs are checked where they enter):
// /dev/zero, a 1 GB sparse file, binary data, a directory, a LIDAR message whose array length is absurd.
// Every tool must exit non-zero within a few seconds with a message naming the file, using little
// memory; every in-process reader must throw its own error type naming the file.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <lcmtypes/lidar_t.hpp>
#include <zlib.h>

#include "common/lcm_log.hpp"
#include "common/text_input.hpp"
#include "common/tum.hpp"
#include "planning/astar_cases.hpp"
#include "sim/route.hpp"
#include "sim/world_file.hpp"
#include "slam/map_file.hpp"
#include "test_process.hpp"
#include "test_files.hpp"
#include "tools/gzip_lines.hpp"
#include "tools/relations_error.hpp"

using botlab_test::bin_path;
using botlab_test::ChildProcess;

namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) { return botlab_test::fresh_dir("reliability_readers/" + name); }

std::string slurp(const std::string& p) { return botlab_test::read_file(p); }

// A 1 GB file of nothing (a hole: no disk space used).
std::string sparse_file(const std::string& dir, const std::string& name, const std::string& head = "") {
  const std::string p = dir + "/" + name;
  std::ofstream(p, std::ios::binary) << head;
  fs::resize_file(p, uint64_t{1} << 30);
  return p;
}

struct ToolRun {
  int status = -1;      // -1: still running at the deadline (a hang)
  std::string output;   // stdout and stderr
  double seconds = 0;
};

// Runs a tool with a deadline; a tool still running then is stopped (by its pid) and reported as a hang.
ToolRun run_tool(const std::vector<std::string>& argv, const std::string& dir,
                 std::chrono::milliseconds deadline = std::chrono::seconds(20)) {
  static int n = 0;
  const std::string out = dir + "/tool_output_" + std::to_string(n++) + ".txt";
  ToolRun r;
  const auto t0 = std::chrono::steady_clock::now();
  ChildProcess p(argv, {}, out);
  r.status = p.wait_for(deadline);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.status < 0) p.stop(std::chrono::milliseconds(500));
  r.output = slurp(out);
  return r;
}

// The largest resident set of any child reaped so far, in MB.
double children_max_rss_mb() {
  struct rusage ru {};
  getrusage(RUSAGE_CHILDREN, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

void expect_refused(const ToolRun& r, const std::string& path, const std::string& what) {
  EXPECT_GE(r.status, 0) << what << ": still running after " << r.seconds << " s (a hang); output: " << r.output;
  EXPECT_NE(r.status, 0) << what << ": accepted; output: " << r.output;
  EXPECT_LT(r.status, 128) << what << ": died of a signal (an uncaught exception?); output: " << r.output;
  EXPECT_NE(r.output.find(path), std::string::npos) << what << ": the message does not name " << path << ": "
                                                     << r.output;
  EXPECT_EQ(r.output.find("bad_alloc"), std::string::npos) << what << ": " << r.output;
  std::printf("%-40s rc %d in %.2f s: %s", what.c_str(), r.status, r.seconds,
              r.output.substr(r.output.rfind('\n', r.output.size() - 2) + 1).c_str());
}

// read() must throw an Error whose message names `path`.
template <class Error, class Read>
void expect_error_naming(const std::string& path, Read read) {
  try {
    read();
    ADD_FAILURE() << path << " was read without an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace

// Each tool on /dev/zero and on a 1 GB sparse file, as the log / map / trajectory / CARMEN input.
TEST(ReadersOnNonInputs, ToolsRefuseDevZeroAndASparseFileQuicklyWithLittleMemory) {
  const std::string d = scratch("tools");
  const std::string sparse = sparse_file(d, "sparse.bin");
  // A sparse file behind a valid map header (the size allowed), and one behind a text line.
  const std::string sparse_map = sparse_file(d, "sparse.map", "0 0 20000 20000 0.05\n");
  const std::string sparse_tum = sparse_file(d, "sparse.tum", "1 0 0 0 0 0 0 1\n");
  for (const std::string& in : {std::string("/dev/zero"), sparse}) {
    expect_refused(run_tool({bin_path("slam_main"), "--log", in, "--out", d + "/slam", "--no-progress"}, d), in,
                   "slam_main --log " + in);
    expect_refused(run_tool({bin_path("slam_main"), "--localization-only", in, "--log", in, "--out", d + "/loc"}, d),
                   in, "slam_main --localization-only " + in);
    expect_refused(run_tool({bin_path("log_info"), in}, d), in, "log_info " + in);
    expect_refused(run_tool({bin_path("log_info"), "--check", in}, d), in, "log_info --check " + in);
    expect_refused(run_tool({bin_path("log2tum"), in, d + "/out.tum"}, d), in, "log2tum " + in);
    expect_refused(run_tool({bin_path("botgui"), "--log", in, "--png", d + "/gui.png", "--quiet"}, d), in,
                   "botgui --log " + in);
    expect_refused(run_tool({bin_path("carmen2lcm"), in, d + "/carmen.log"}, d), in, "carmen2lcm " + in);
    expect_refused(run_tool({bin_path("map_compare"), in, in}, d), in, "map_compare " + in);
    expect_refused(run_tool({bin_path("relations_error"), in, in}, d), in, "relations_error " + in);
    expect_refused(run_tool({bin_path("mbot_sim"), "--world", in, "--write-map", d + "/w.map"}, d), in,
                   "mbot_sim --world " + in);
  }
  expect_refused(run_tool({bin_path("map_compare"), sparse_map, sparse_map}, d), sparse_map, "map_compare header+hole");
  expect_refused(run_tool({bin_path("relations_error"), sparse_tum, sparse_tum}, d), sparse_tum,
                 "relations_error header+hole");
  EXPECT_FALSE(fs::exists(d + "/carmen.log")) << "a failed import left an output";
  // The tools read at most a chunk of each: nothing like the gigabyte they claim to be.
  const double rss = children_max_rss_mb();
  std::printf("largest child resident set: %.0f MB\n", rss);
  EXPECT_LT(rss, 600.0);
}

TEST(ReadersOnNonInputs, InProcessReadersThrowTheirOwnErrorNamingTheFile) {
  const std::string d = scratch("inproc");
  const std::string sparse = sparse_file(d, "sparse.bin");
  const std::string png = d + "/image.png";
  std::ofstream(png, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
  for (const std::string& in : {std::string("/dev/zero"), sparse, png, d}) {
    expect_error_naming<botlab::MapFileError>(in, [&] { botlab::load_map(in); });
    expect_error_naming<std::runtime_error>(in, [&] { botlab::read_tum(in); });
    expect_error_naming<std::runtime_error>(in, [&] { botlab::read_relations(in); });
    expect_error_naming<botlab::PosesFileError>(in, [&] { botlab::read_poses_file(in); });
    expect_error_naming<botlab::WorldFileError>(in, [&] { botlab::load_world_file(in); });
    expect_error_naming<botlab::RouteError>(in, [&] { botlab::load_route(in); });
    expect_error_naming<std::runtime_error>(in, [&] { botlab::LogReader r(in); });
    expect_error_naming<std::runtime_error>(in, [&] {
      botlab::GzipLineReader r(in);
      std::string line;
      while (r.next(&line)) {
      }
    });
  }
}

// A file of the wrong kind: the message says which kind was expected, names the file and line, and
// copies none of the file's bytes.
TEST(ReadersOnNonInputs, ToolsSayALogIsNotAMapAndATextFileIsNotALog) {
  const std::string d = scratch("wrong_kind");
  const std::string data = BOTLAB_DATA_DIR;
  const std::string log = data + "/obstacle_10mx10m_5cm.log";
  const std::string map = data + "/obstacle_10mx10m_5cm.map";
  const std::string readme = std::string(BOTLAB_SOURCE_DIR) + "/README.md";
  const std::string poses = data + "/astar/open_space_poses.txt";
  struct Case {
    std::vector<std::string> argv;
    std::string path, message;
  };
  const std::vector<Case> cases = {
      {{bin_path("slam_main"), "--log", readme, "--out", d + "/a"}, readme, readme + ": not an LCM log file"},
      {{bin_path("slam_main"), "--localization-only", log, "--log", log, "--out", d + "/b"}, log,
       log + ":1: not a map file: not a text file (byte 0x01 at offset 3)"},
      {{bin_path("astar_test"), "--map", log, "--poses", poses}, log, log + ":1: not a map file"},
      {{bin_path("map_compare"), log, map}, log, log + ":1: not a map file"},
      {{bin_path("map_compare"), readme, map}, readme,
       readme + ":1: not a map file: bad header: origin_x is not a number ('#')"},
  };
  for (const Case& c : cases) {
    const ToolRun r = run_tool(c.argv, d);
    expect_refused(r, c.path, c.argv[0] + " " + c.argv[1]);
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    for (const char ch : r.output)
      EXPECT_TRUE(ch == '\n' || (ch >= 0x20 && ch < 0x7f)) << "unprintable byte in the output: " << r.output;
  }
}

// A FIFO nobody writes to blocked open(2) for ever: now an empty input, refused at once.
TEST(ReadersOnNonInputs, AFifoWithoutAWriterIsNoHang) {
  const std::string d = scratch("fifo");
  const std::string fifo = d + "/input.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_refused(run_tool({bin_path("carmen2lcm"), fifo, d + "/out.log"}, d, std::chrono::seconds(10)), fifo,
                 "carmen2lcm on a FIFO");
  expect_refused(run_tool({bin_path("map_compare"), fifo, fifo}, d, std::chrono::seconds(10)), fifo,
                 "map_compare on a FIFO");
  expect_refused(run_tool({bin_path("log_info"), fifo}, d, std::chrono::seconds(10)), fifo, "log_info on a FIFO");
}

// A gzip file that decompresses to zeros, and one that is a single endless line: refused, bounded.
TEST(ReadersOnNonInputs, GzipOfZerosOrOfOneHugeLineIsRefused) {
  const std::string d = scratch("gzip");
  const std::string zeros = d + "/zeros.log.gz";
  const std::string line = d + "/line.log.gz";
  for (const auto& [path, byte] : {std::pair<std::string, char>{zeros, '\0'}, {line, 'x'}}) {
    gzFile f = gzopen(path.c_str(), "wb9");
    ASSERT_NE(f, nullptr);
    const std::string block(1 << 20, byte);
    for (int i = 0; i < 64; ++i) gzwrite(f, block.data(), static_cast<unsigned>(block.size()));
    gzclose(f);
  }
  expect_refused(run_tool({bin_path("carmen2lcm"), zeros, d + "/a.log"}, d), zeros, "carmen2lcm gzip of zeros");
  expect_refused(run_tool({bin_path("carmen2lcm"), line, d + "/b.log"}, d), line, "carmen2lcm gzip, one line");
}

// log_info --check used lcm-gen's unchecked decoder: a LIDAR whose num_ranges is 0x7fffffff made it
// allocate 2^31 beams (std::bad_alloc). It is a message that does not decode: exit status 2, counted.
TEST(ReadersOnNonInputs, LogInfoCheckCountsAnAbsurdBeamCountAsUndecodable) {
  const std::string d = scratch("check");
  const std::string log = d + "/absurd.log";
  {
    botlab::LogWriter w(log);
    lidar_t ok{};
    ok.utime = 1;
    ok.num_ranges = 2;
    ok.ranges = {1.0f, 2.0f};
    ok.thetas = {0.0f, 0.1f};
    ok.times = {1, 2};
    ok.intensities = {0.0f, 0.0f};
    std::vector<uint8_t> buf(ok.getEncodedSize());
    ok.encode(buf.data(), 0, static_cast<int>(buf.size()));
    w.write_raw("LIDAR", 1, buf.data(), static_cast<int>(buf.size()));
    // num_ranges (bytes 16..19 after the fingerprint and utime) made 0x7fffffff.
    buf[16] = 0x7f;
    buf[17] = buf[18] = buf[19] = 0xff;
    w.write_raw("LIDAR", 2, buf.data(), static_cast<int>(buf.size()));
    w.close();
  }
  const ToolRun r = run_tool({bin_path("log_info"), "--check", "--json", log}, d);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(r.output.find("bad_alloc"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"undecodable\": 1"), std::string::npos) << r.output;
}
