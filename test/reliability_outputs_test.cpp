// Outputs that survive a crash (DESIGN.md: outputs): every file appears whole or not at all, a reused
// --out directory never mixes two runs (summary.json, written last, lists the run's files), a full
// disk is an error, and an offline run stopped by SIGINT / SIGTERM writes what it has.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/lcm_log.hpp"
#include "slam/map_file.hpp"
#include "test_process.hpp"
#include "test_files.hpp"

using botlab_test::bin_path;
using botlab_test::ChildProcess;

namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using std::chrono::seconds;

const std::string kLog = std::string(BOTLAB_DATA_DIR) + "/obstacle_10mx10m_5cm.log";

std::string scratch(const std::string& name) { return botlab_test::fresh_dir("reliability_outputs/" + name); }

std::string slurp(const std::string& p) { return botlab_test::read_file(p); }

// The name of a file in dir starting with prefix, or "".
std::string find_prefixed(const std::string& dir, const std::string& prefix) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(prefix, 0) == 0) return f;
  }
  return "";
}

// Polls (every millisecond) until pred() holds or the timeout passes.
template <class Pred>
bool wait_until(Pred pred, milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(milliseconds(1));
  }
  return true;
}

std::vector<std::string> slam_args(const std::string& out, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a = {bin_path("slam_main"), "--log", kLog, "--out", out, "--no-progress"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// Every file summary.json lists exists with the size it gives; the maps load; slam.log reads to its end.
void expect_consistent_set(const std::string& dir) {
  ASSERT_TRUE(fs::exists(dir + "/summary.json")) << dir;
  const nlohmann::json s = nlohmann::json::parse(slurp(dir + "/summary.json"));
  ASSERT_TRUE(s.contains("run")) << "summary.json is not stamped with its run";
  const auto& files = s["run"]["files"];
  for (const char* f : {"map.map", "map.png", "map.pgm", "map.yaml", "slam.log"}) {
    ASSERT_TRUE(files.contains(f)) << f << " not in the run's set";
    EXPECT_EQ(fs::file_size(dir + "/" + f), files[f].get<uintmax_t>()) << f;
  }
  for (const auto& [name, size] : files.items())
    EXPECT_EQ(fs::file_size(dir + "/" + name), size.get<uintmax_t>()) << name;
  EXPECT_NO_THROW(botlab::load_map(dir + "/map.map"));
  botlab::LogReader r(dir + "/slam.log");
  const botlab::LogReadStats& st = r.run();
  EXPECT_FALSE(st.truncated);
  EXPECT_GT(st.events, 0);
  EXPECT_EQ(find_prefixed(dir, "map.map.partial-"), "") << "a temporary left behind";
}

}  // namespace

// Killed while map.map is being written (a 4000 x 4000 map: tens of MB): the final name holds the old
// map or the whole new one, never half a file. The old writer streamed into map.map itself.
TEST(Outputs, AKillWhileWritingTheMapLeavesNoHalfFile) {
  const std::string d = scratch("kill_map");
  const std::vector<std::string> big = {"--mapping-only", "--pose-channel", "TRUE_POSE", "--set", "map.every_n_scans=0",
                                        "--map-width", "200", "--map-height", "200"};
  int killed_while_writing = 0;
  for (int attempt = 0; attempt < 3; ++attempt) {
    fs::remove_all(d + "/out");
    ChildProcess p(slam_args(d + "/out", big), {}, d + "/slam_main.txt");
    // The moment anything named map.map* appears, the map is being written: kill at once.
    const bool writing = wait_until([&] { return !find_prefixed(d + "/out", "map.map").empty() || !p.alive(); },
                                    seconds(120));
    ASSERT_TRUE(writing) << "slam_main never wrote map.map";
    if (!p.alive()) continue;  // finished before the poll saw it
    p.signal(SIGKILL);
    p.wait_for(seconds(10));
    ++killed_while_writing;
    if (fs::exists(d + "/out/map.map")) {
      const botlab::OccupancyGrid g = botlab::load_map(d + "/out/map.map");  // throws on half a file
      EXPECT_EQ(g.width(), 4000);
    }
    EXPECT_FALSE(fs::exists(d + "/out/summary.json")) << "a summary for a run that did not finish";
  }
  EXPECT_GT(killed_while_writing, 0) << "no kill landed while the map was written";
}

// A second run in the same --out directory, killed half way: none of the first run's files may remain
// beside the second's (a summary.json and map.png of run 1 next to a truncated slam.log of run 2).
TEST(Outputs, AReusedOutDirectoryNeverMixesTwoRuns) {
  const std::string d = scratch("reuse");
  const std::string out = d + "/out";
  {
    ChildProcess first(slam_args(out, {"--mapping-only", "--pose-channel", "TRUE_POSE"}), {}, d + "/first.txt");
    ASSERT_EQ(first.wait_for(seconds(120)), 0) << slurp(d + "/first.txt");
  }
  expect_consistent_set(out);
  // Full SLAM with many particles: slow enough to be killed mid-run.
  ChildProcess second(slam_args(out, {"--num-particles", "20000"}), {}, d + "/second.txt");
  ASSERT_TRUE(wait_until([&] { return !find_prefixed(out, "slam.log.partial-").empty() || !second.alive(); },
                         seconds(60)));
  ASSERT_TRUE(second.alive()) << "the second run ended before it could be killed: " << slurp(d + "/second.txt");
  second.signal(SIGKILL);
  second.wait_for(seconds(10));
  for (const char* f : {"summary.json", "map.map", "map.png", "map.pgm", "map.yaml", "slam.log", "trajectory.tum",
                        "truth.tum"})
    EXPECT_FALSE(fs::exists(out + "/" + f)) << f << " of the first run is still there beside the killed second run";
  // A third, complete run: one consistent set again, the killed run's temporary removed.
  ChildProcess third(slam_args(out, {"--mapping-only", "--pose-channel", "TRUE_POSE"}), {}, d + "/third.txt");
  ASSERT_EQ(third.wait_for(seconds(120)), 0) << slurp(d + "/third.txt");
  expect_consistent_set(out);
  EXPECT_EQ(find_prefixed(out, "slam.log.partial-"), "");
}

// map.png and map.pgm onto a full disk (/dev/full) exited 0 with empty files: now a non-zero exit
// naming the file and the reason, and no summary.json claiming a complete run.
TEST(Outputs, AFullDiskIsAnErrorForEveryOutput) {
  if (::access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no writable /dev/full";
  const std::string d = scratch("full");
  for (const char* f : {"map.png", "map.pgm", "map.map", "map.yaml", "slam.log"}) {
    const std::string out = d + "/" + f;
    fs::create_directories(out);
    fs::create_symlink("/dev/full", out + "/" + f);
    ChildProcess p(slam_args(out, {"--mapping-only", "--pose-channel", "TRUE_POSE"}), {}, d + "/out.txt");
    const int rc = p.wait_for(seconds(120));
    const std::string msg = slurp(d + "/out.txt");
    EXPECT_NE(rc, 0) << f << " onto a full disk: exit 0: " << msg;
    EXPECT_NE(msg.find(f), std::string::npos) << msg;
    EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(out + "/summary.json")) << f;
  }
  // The tools' outputs, and mbot_sim's.
  const std::string world = std::string(BOTLAB_DATA_DIR) + "/worlds/obstacle.world";
  const std::vector<std::vector<std::string>> tools = {
      {bin_path("log2tum"), kLog, "/dev/full"},
      {bin_path("mbot_sim"), "--world", world, "--write-map", "/dev/full"},
      {bin_path("mbot_sim"), "--world", world, "--write-png", "/dev/full"},
  };
  for (const auto& argv : tools) {
    ChildProcess p(argv, {}, d + "/tool.txt");
    const int rc = p.wait_for(seconds(60));
    const std::string msg = slurp(d + "/tool.txt");
    EXPECT_NE(rc, 0) << argv[0] << " " << argv[1] << ": exit 0 onto /dev/full: " << msg;
    EXPECT_NE(msg.find("/dev/full"), std::string::npos) << msg;
  }
}

// SIGINT and SIGTERM to an offline run: it stops soon, writes the maps, trajectory, slam.log and a
// summary saying it was stopped, all one consistent set, and exits 0 (as a live run does).
TEST(Outputs, AnOfflineRunStopsCleanlyOnSigintAndSigterm) {
  for (const int sig : {SIGINT, SIGTERM}) {
    const std::string d = scratch(std::string("signal_") + std::to_string(sig));
    const std::string out = d + "/out";
    ChildProcess p(slam_args(out, {"--num-particles", "20000"}), {}, d + "/run.txt");
    // Running: slam.log has events in it.
    ASSERT_TRUE(wait_until(
        [&] {
          const std::string f = find_prefixed(out, "slam.log.partial-");
          std::error_code ec;
          return (!f.empty() && fs::file_size(out + "/" + f, ec) > 100000) || !p.alive();
        },
        seconds(120)));
    ASSERT_TRUE(p.alive()) << "ended before the signal: " << slurp(d + "/run.txt");
    const auto t0 = std::chrono::steady_clock::now();
    p.signal(sig);
    const int rc = p.wait_for(seconds(60));
    const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("signal %d: exit %d after %.2f s\n", sig, rc, stop_s);
    ASSERT_EQ(rc, 0) << slurp(d + "/run.txt");
    expect_consistent_set(out);
    const nlohmann::json s = nlohmann::json::parse(slurp(out + "/summary.json"));
    EXPECT_TRUE(s["stopped_by_signal"].is_string()) << s.dump(2);
    EXPECT_LT(s["log_read_fraction"].get<double>(), 1.0);
    EXPECT_GT(s["scans"].get<int>(), 0);
    EXPECT_TRUE(fs::exists(out + "/trajectory.tum"));
  }
}
