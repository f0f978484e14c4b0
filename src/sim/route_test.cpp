#include "sim/route.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/mbot_sim.hpp"
#include "sim/world_file.hpp"

using namespace botlab;

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_route(text, "r.route");
  } catch (const RouteError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Route, ParsesCommandsAndRepeats) {
  const Route r = parse_route("speed 0.2  # slow\nwait 1\nrepeat 2\n goto 1 0\n repeat 2\n  turn 90\n end\nend\ndrive 0.1 0 2\n", "r");
  ASSERT_EQ(r.steps.size(), 8u);
  EXPECT_EQ(r.steps[0].kind, RouteStep::Kind::kWait);
  EXPECT_EQ(r.steps[1].kind, RouteStep::Kind::kGoto);
  EXPECT_DOUBLE_EQ(r.steps[1].speed, 0.2);
  EXPECT_EQ(r.steps[1].line, 4);
  EXPECT_NEAR(r.steps[2].heading, M_PI / 2, 1e-12);
  EXPECT_EQ(r.steps[4].kind, RouteStep::Kind::kGoto);
  EXPECT_EQ(r.steps[7].kind, RouteStep::Kind::kDrive);
  EXPECT_EQ(r.steps[7].text, "drive 0.1 0 2");
}

TEST(Route, ErrorsNameFileAndLine) {
  EXPECT_EQ(error_of("goto 1\n"), "r.route:1: 'goto' takes 2 numbers, got 1");
  EXPECT_EQ(error_of("wait 1\nfly 2\n"),
            "r.route:2: unknown command 'fly' (expected speed, turn_rate, goto, turn, drive, wait, repeat or end)");
  EXPECT_EQ(error_of("repeat 2\ngoto 1 1\n"), "r.route:1: 'repeat' without a matching 'end'");
  EXPECT_EQ(error_of("goto 1 1\nend\n"), "r.route:2: 'end' without a 'repeat'");
  EXPECT_EQ(error_of("speed 3\n"), "r.route:1: 'speed' must be in (0, 0.5] m/s");
  EXPECT_EQ(error_of("goto 1 x\n"), "r.route:1: 'goto': 'x' is not a number");
  // A binary or huge token is quoted as an excerpt, never copied raw to the terminal.
  EXPECT_EQ(error_of("f\x01y 1\n"),
            "r.route:1: unknown command 'f\\x01y' (expected speed, turn_rate, goto, turn, drive, wait, repeat or end)");
  EXPECT_EQ(error_of("goto 1 " + std::string(100, 'z') + "\n"),
            "r.route:1: 'goto': '" + std::string(24, 'z') + "'... is not a number");
  EXPECT_EQ(error_of("# empty\n"), "r.route: the route has no goto, turn, drive or wait command");
  EXPECT_THROW(load_route("/nonexistent.route"), RouteError);
}

TEST(RouteDriver, DrivesASquareInTheSimulator) {
  const World w = parse_world_file("loop -2 -2 2 -2 2 2 -2 2\n", "room");
  MbotSim sim(w, SimParams{});
  RouteDriver d(parse_route("goto 1 0\ngoto 1 1\ngoto 0 1\ngoto 0 0\nturn 0\n", "sq"));
  double max_off = 0;  // distance from the square's outline
  for (int i = 0; i < 3000; ++i) {
    const DriveCommand c = d.update(sim.utime(), sim.true_pose());
    ASSERT_FALSE(c.failed) << c.message;
    if (c.done) break;
    sim.set_command(c.v, c.w);
    sim.step(0.02);
    const Pose2D& p = sim.true_pose();
    const double off = std::min({std::abs(p.y), std::abs(p.x - 1), std::abs(p.y - 1), std::abs(p.x)});
    max_off = std::max(max_off, off);
  }
  EXPECT_TRUE(d.update(sim.utime(), sim.true_pose()).done);
  EXPECT_LT(distance(sim.true_pose(), Pose2D{}), 0.03);
  EXPECT_LT(std::abs(sim.true_pose().theta), 0.03);
  EXPECT_LT(max_off, 0.1);
  EXPECT_EQ(sim.collision_count(), 0);
}

TEST(RouteDriver, GivesUpWhenBlocked) {
  const World w = parse_world_file("loop -2 -2 2 -2 2 2 -2 2\nwall 0.5 -1 0.5 1\n", "room");
  MbotSim sim(w, SimParams{});
  RouteDriver d(parse_route("goto 1 0\n", "blocked.route"));
  DriveCommand c;
  for (int i = 0; i < 10000 && !c.failed; ++i) {
    c = d.update(sim.utime(), sim.true_pose());
    sim.set_command(c.v, c.w);
    sim.step(0.02);
  }
  EXPECT_TRUE(c.failed);
  EXPECT_NE(c.message.find("blocked.route:1: 'goto 1 0' made no progress"), std::string::npos) << c.message;
}
