// The programs' configuration files: the shipped config/*.yaml is what the program prints as its defaults
// (so the documented defaults never drift from the code), and a bad file is refused naming file, line and key.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_files.hpp"
#include "test_process.hpp"

namespace {

using botlab_test::read_file;

const char* kPrograms[] = {"astar_test", "explore_bench", "mbot_sim", "motion_controller", "motion_planner", "slam_main"};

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
      {"astar_test", "astar:\n  robot_radius_m: -0.1\nradius: 1\n",
       {":2: 'astar.robot_radius_m'", ":3: unknown key 'radius'"}},
      {"explore_bench",
       "planner:\n  astar:\n    robot_radius_m: -1\nsim:\n  lidar:\n    dropout_probability: 2\nslam:\n  loop:\n"
       "    beam_stride: 0\nparticles: 5\n",
       {":3: 'planner.astar.robot_radius_m'", ":6: 'sim.lidar.dropout_probability'", ":9: 'slam.loop.beam_stride'",
        ":10: unknown key 'particles'"}},
      {"mbot_sim", "lidar:\n  beams_per_rev: 0\n  beams: 3\nodometry:\n  slip_sigma: x\n",
       {":2: 'lidar.beams_per_rev'", ":3: unknown key 'lidar.beams'", ":5: 'odometry.slip_sigma'"}},
      {"motion_controller", "max_v: 0.3\nmax_vv: 1\nmax_w: -2\n", {":2: unknown key 'max_vv'", ":3: 'max_w'"}},
      {"motion_planner", "astar:\n  robot_radius_m: -0.1\n  radius: 2\ngoal_tolerance_m: x\n",
       {":2: 'astar.robot_radius_m'", ":3: unknown key 'astar.radius'", ":4: 'goal_tolerance_m'"}},
      {"slam_main", "filter:\n  sensor:\n    sigma_hit_m: 0\n  particles: 5\nslam:\n  front_end: maybe\n",
       {":3: 'filter.sensor.sigma_hit_m'", ":4: unknown key 'filter.particles'", ":6: 'slam.front_end'"}},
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

// The real robot's partial file (scripts/mbot_robot.sh) loads and changes only what it names.
TEST(ConfigFiles, TheMbotFileChangesOnlyTheBehindWeight) {
  const std::string exe = botlab_test::bin_path("slam_main");
  const auto defaults = botlab_test::run_command(exe + " --print-config", false);
  const auto mbot = botlab_test::run_command(
      exe + " --config " + std::string(BOTLAB_SOURCE_DIR) + "/config/slam_main_mbot.yaml --print-config", false);
  ASSERT_EQ(mbot.status, 0) << mbot.output;
  const auto diff = [](const std::string& a, const std::string& b) {
    std::istringstream sa(a), sb(b);
    std::string la, lb, out;
    while (std::getline(sa, la) && std::getline(sb, lb))
      if (la != lb) out += lb + "\n";
    return out;
  };
  const std::string changed = diff(defaults.output, mbot.output);
  EXPECT_NE(changed.find("behind_weight: 0.1"), std::string::npos) << changed;
  EXPECT_EQ(std::count(changed.begin(), changed.end(), '\n'), 1) << changed;
}

// The value of the first line holding `key: ` in a printed configuration ("" when there is none).
std::string printed_value(const std::string& config, const std::string& key) {
  std::istringstream in(config);
  std::string line;
  while (std::getline(in, line)) {
    const auto k = line.find(key + ": ");
    if (k == std::string::npos || line.find_first_not_of(' ') != k) continue;
    const std::string rest = line.substr(k + key.size() + 2);
    return rest.substr(0, rest.find(' '));
  }
  return "";
}

// Goal planning, exploration and the A* cases plan for one robot: the same radius in every program, and the
// explore harness simulates the same robot as mbot_sim.
TEST(ConfigFiles, TheProgramsShareOneRobotRadiusAndOneSimulatedRobot) {
  const auto print = [](const std::string& program) {
    const auto r = botlab_test::run_command(botlab_test::bin_path(program) + " --print-config", false);
    EXPECT_EQ(r.status, 0) << program;
    return r.output;
  };
  const std::string planner = print("motion_planner"), bench = print("explore_bench"), cases = print("astar_test");
  const std::string radius = printed_value(planner, "robot_radius_m");
  ASSERT_FALSE(radius.empty()) << planner;
  const auto planner_section = bench.find("\nplanner:");
  ASSERT_NE(planner_section, std::string::npos) << bench;
  EXPECT_EQ(printed_value(bench.substr(planner_section), "robot_radius_m"), radius);
  EXPECT_EQ(printed_value(cases, "robot_radius_m"), radius);
  // explore_bench's sim section is mbot_sim's file (without its live-only keys), indented one level.
  const std::string sim = print("mbot_sim");
  std::istringstream in(sim);
  std::string line;
  std::getline(in, line);  // the heading names the program
  while (std::getline(in, line)) {
    if (line.rfind("live:", 0) == 0) break;
    EXPECT_NE(bench.find("\n  " + line + "\n"), std::string::npos) << line;
  }
}

// --set overrides one key after the file, and names a bad one.
TEST(ConfigFiles, SetOverridesAKeyAndNamesABadOne) {
  const std::string exe = botlab_test::bin_path("slam_main");
  const auto r = botlab_test::run_command(exe + " --set map.block_m=7.5 --print-config", false);
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("block_m: 7.5"), std::string::npos);
  const auto bad = botlab_test::run_command(exe + " --set map.blocks=2");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--set map.blocks=2: unknown key 'map.blocks'"), std::string::npos) << bad.output;
}

}  // namespace
