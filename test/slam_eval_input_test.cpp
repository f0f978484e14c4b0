// slam_eval on bad input (inputs are checked where they enter, docs/design.md 3): an empty trajectory, a trajectory of another
// log and a missing --trajectory file each end with a non-zero status and a message naming the file,
// never a table of zeros.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_process.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kLog = std::string(BOTLAB_SOURCE_DIR) + "/data/obstacle_10mx10m_5cm.log";

std::string temp_dir(const std::string& name) {
  const std::string d = (fs::temp_directory_path() / ("slam_eval_input_test_" + name)).string();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

botlab_test::CommandResult eval(const std::string& dir, const std::string& extra = "") {
  return botlab_test::run_command(botlab_test::bin_path("slam_eval") + " " + dir + " --log " + kLog + " " + extra);
}

TEST(SlamEvalInput, EmptyTrajectoryIsAnErrorNamingTheFile) {
  if (!botlab_test::file_exists(kLog)) GTEST_SKIP() << "no shipped log";
  const std::string d = temp_dir("empty");
  std::ofstream(d + "/trajectory.tum").close();
  const auto r = eval(d);
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(d + "/trajectory.tum"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no pose"), std::string::npos) << r.output;
}

TEST(SlamEvalInput, TrajectoryOutsideTheTruthsTimeSpanIsAnError) {
  if (!botlab_test::file_exists(kLog)) GTEST_SKIP() << "no shipped log";
  const std::string d = temp_dir("other_log");
  std::ofstream f(d + "/trajectory.tum");
  f << "# a trajectory from 1970\n10.0 0 0 0 0 0 0 1\n10.2 0.1 0 0 0 0 0 1\n";
  f.close();
  const auto r = eval(d);
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("none of its 2 poses"), std::string::npos) << r.output;
}

TEST(SlamEvalInput, MissingTrajectoryOptionFileIsAnError) {
  if (!botlab_test::file_exists(kLog)) GTEST_SKIP() << "no shipped log";
  const std::string d = temp_dir("missing");
  const auto r = eval(d, "--trajectory " + d + "/nothing.tum");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(d + "/nothing.tum"), std::string::npos) << r.output;
}

}  // namespace
