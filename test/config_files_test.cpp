// The programs' configuration files: the shipped config/*.yaml is what the program prints as its defaults
// (so the documented defaults never drift from the code), and a bad file is refused naming file, line and key.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_files.hpp"
#include "test_process.hpp"

namespace {

using botlab_test::read_file;

const char* kPrograms[] = {"motion_controller", "motion_planner"};

TEST(ConfigFiles, ShippedFilesAreThePrintedDefaults) {
  for (const std::string program : kPrograms) {
    const auto r = botlab_test::run_command(botlab_test::bin_path(program) + " --print-config", false);
    ASSERT_EQ(r.status, 0) << program;
    const std::string shipped = std::string(BOTLAB_SOURCE_DIR) + "/config/" + program + ".yaml";
    EXPECT_EQ(read_file(shipped), r.output)
        << shipped << " differs from `" << program << " --print-config`: regenerate it with that command";
  }
}

struct BadConfig {
  std::string program;
  std::string yaml;
  std::vector<std::string> errors;  // each expected after "FILE:"
};

TEST(ConfigFiles, AProgramLoadsItsShippedFileAndRefusesABadOne) {
  const std::vector<BadConfig> cases = {
      {"motion_controller", "max_v: 0.3\nmax_vv: 1\nmax_w: -2\n", {":2: unknown key 'max_vv'", ":3: 'max_w'"}},
      {"motion_planner", "astar:\n  robot_radius_m: -0.1\n  radius: 2\ngoal_tolerance_m: x\n",
       {":2: 'astar.robot_radius_m'", ":3: unknown key 'astar.radius'", ":4: 'goal_tolerance_m'"}},
  };
  ASSERT_EQ(cases.size(), std::size(kPrograms));
  for (const auto& c : cases) {
    const std::string exe = botlab_test::bin_path(c.program);
    const std::string shipped = std::string(BOTLAB_SOURCE_DIR) + "/config/" + c.program + ".yaml";
    const auto ok = botlab_test::run_command(exe + " --config " + shipped + " --print-config", false);
    EXPECT_EQ(ok.status, 0) << ok.output;
    EXPECT_EQ(ok.output, read_file(shipped));
    const std::string bad = ::testing::TempDir() + "/bad_" + c.program + ".yaml";
    {
      std::ofstream f(bad);
      f << c.yaml;
    }
    const auto r = botlab_test::run_command(exe + " --config " + bad);
    EXPECT_EQ(r.status, 2) << r.output;
    for (const auto& e : c.errors) EXPECT_NE(r.output.find(bad + e), std::string::npos) << e << "\n" << r.output;
  }
}

}  // namespace
