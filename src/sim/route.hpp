#pragma once
// Routes for the simulator's scripted mode, and the simple driver that follows them.
//
// Route file: one command a line; '#' starts a comment; metres, degrees, seconds.
//   speed V             cruise speed of the goto commands that follow (default 0.3 m/s, max 0.5)
//   turn_rate W         top turn rate of goto and turn (default 1.5 rad/s)
//   goto X Y            drive to the point X Y (world frame): turn in place toward it when it lies more
//                       than 30 degrees off the heading, then drive, steering toward it, and slow down
//                       to stop within 3 cm of it
//   turn DEG            turn in place to the absolute heading DEG (counter-clockwise from +x)
//   drive V W SECONDS   hold the velocity command V (m/s) W (rad/s) for SECONDS
//   wait SECONDS        stand still for SECONDS
//   repeat N ... end    repeat the enclosed commands N times (may nest)
// The driver steers with the pose it is given (the scripted mode gives it the TRUE pose, so the
// robot really drives the route while its odometry drifts).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/pose.hpp"

namespace botlab {

class RouteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RouteStep {
  enum class Kind { kGoto, kTurn, kDrive, kWait } kind = Kind::kWait;
  double x = 0, y = 0;         // goto target
  double heading = 0;          // turn target, radians
  double v = 0, w = 0;         // drive command
  double seconds = 0;          // drive / wait duration
  double speed = 0.3;          // goto cruise speed (m/s)
  double turn_rate = 1.5;      // goto / turn top turn rate (rad/s)
  int line = 0;                // line in the route file
  std::string text;            // the source line, for messages
};

struct Route {
  std::string name;
  std::vector<RouteStep> steps;  // repeats expanded
};

// Parses a route; `name` is used in messages. Throws RouteError naming name:line.
Route parse_route(const std::string& text, const std::string& name);
Route load_route(const std::string& path);

struct DriverParams {
  double goal_tolerance = 0.03;       // m: a goto is done within this distance
  double heading_tolerance = 0.02;    // rad: a turn is done within this heading error
  double turn_in_place_angle = 0.52;  // rad (30 deg): farther off than this, turn before driving
  double turn_done_angle = 0.05;      // rad: the turn-in-place phase of a goto ends within this
  double near_goal = 0.15;            // m: this close, keep driving rather than turn in place
  double min_turn_rate = 0.2;         // rad/s: slowest turn while turning in place
  double heading_gain = 2.5;          // w = gain * heading error while driving
  double decel = 0.4;                 // m/s^2 and rad/s^2 scale of the stopping profile
  double min_speed = 0.04;            // m/s: never creep slower than this toward a goal
  double slack_s = 15.0;              // a step may take this long beyond its nominal duration
};

struct DriveCommand {
  double v = 0, w = 0;
  bool done = false;     // the route is finished
  bool failed = false;   // a step took far too long (no progress)
  std::string message;   // why it failed
  int step_index = -1;   // the step being driven
};

class RouteDriver {
 public:
  RouteDriver(Route route, const DriverParams& params = {});
  // The command for now, given the pose the robot is at.
  DriveCommand update(int64_t utime, const Pose2D& pose);
  const Route& route() const { return route_; }
  // The step being driven (for messages); nullptr when done.
  const RouteStep* current() const;

 private:
  bool step_goto(const RouteStep& s, const Pose2D& pose, DriveCommand* c);
  bool step_turn(const RouteStep& s, const Pose2D& pose, DriveCommand* c);
  double nominal_seconds(const RouteStep& s, const Pose2D& pose) const;

  Route route_;
  DriverParams p_;
  std::size_t index_ = 0;
  bool started_ = false;
  bool turning_ = false;      // goto: in the turn-in-place phase
  int64_t step_start_ = 0;
  double step_budget_s_ = 0;
};

}  // namespace botlab
