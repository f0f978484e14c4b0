#include "sim/route.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <fstream>
#include <sstream>

#include "common/text_input.hpp"

namespace botlab {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kMaxSteps = 1000000;  // refuse routes that expand to absurd lengths (repeat typos)

struct Line {
  int no;
  std::string keyword;
  std::vector<double> v;
  std::string text;
};

class RouteParser {
 public:
  explicit RouteParser(const std::string& name) : name_(name) {}

  Route parse(const std::string& text) {
    std::istringstream in(text);
    std::string raw;
    int no = 0;
    while (std::getline(in, raw)) {
      ++no;
      std::string line = raw;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      std::istringstream words(line);
      Line l{no, "", {}, ""};
      if (!(words >> l.keyword)) continue;
      std::string w;
      while (words >> w) {
        char* end = nullptr;
        const double d = std::strtod(w.c_str(), &end);
        if (end == w.c_str() || *end != '\0' || !std::isfinite(d))
          fail(no, quote_excerpt(l.keyword) + ": " + quote_excerpt(w) + " is not a number");
        l.v.push_back(d);
      }
      const auto b = line.find_first_not_of(" \t"), e = line.find_last_not_of(" \t\r");
      l.text = line.substr(b, e - b + 1);
      lines_.push_back(l);
    }
    Route r;
    r.name = name_;
    std::size_t i = 0;
    if (expand(&i, &r.steps)) fail(lines_[i - 1].no, "'end' without a 'repeat'");
    if (r.steps.empty()) fail(0, "the route has no goto, turn, drive or wait command");
    return r;
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw RouteError(name_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
  }

  void need(const Line& l, std::size_t n) const {
    if (l.v.size() != n)
      fail(l.no, "'" + l.keyword + "' takes " + std::to_string(n) + " numbers, got " + std::to_string(l.v.size()));
  }

  // Expands lines from *i up to and including an 'end' (returns true) or to the end of the file.
  bool expand(std::size_t* i, std::vector<RouteStep>* out) {
    while (*i < lines_.size()) {
      const Line& l = lines_[*i];
      ++*i;
      if (l.keyword == "end") {
        need(l, 0);
        return true;
      }
      if (l.keyword == "repeat") {
        need(l, 1);
        if (l.v[0] < 1 || l.v[0] != std::floor(l.v[0]) || l.v[0] > 10000)
          fail(l.no, "'repeat' takes a whole count from 1 to 10000");
        std::vector<RouteStep> body;
        if (!expand(i, &body)) fail(l.no, "'repeat' without a matching 'end'");
        for (int k = 0; k < static_cast<int>(l.v[0]); ++k) {
          if (out->size() + body.size() > static_cast<std::size_t>(kMaxSteps)) fail(l.no, "the route expands to too many steps");
          out->insert(out->end(), body.begin(), body.end());
        }
        continue;
      }
      statement(l, out);
    }
    return false;
  }

  void statement(const Line& l, std::vector<RouteStep>* out) {
    RouteStep s;
    s.line = l.no;
    s.text = l.text;
    s.speed = speed_;
    s.turn_rate = turn_rate_;
    if (l.keyword == "speed") {
      need(l, 1);
      if (!(l.v[0] > 0 && l.v[0] <= 0.5)) fail(l.no, "'speed' must be in (0, 0.5] m/s");
      speed_ = l.v[0];
      return;
    }
    if (l.keyword == "turn_rate") {
      need(l, 1);
      if (!(l.v[0] > 0 && l.v[0] <= 3.0)) fail(l.no, "'turn_rate' must be in (0, 3] rad/s");
      turn_rate_ = l.v[0];
      return;
    }
    if (l.keyword == "goto") {
      need(l, 2);
      s.kind = RouteStep::Kind::kGoto;
      s.x = l.v[0];
      s.y = l.v[1];
    } else if (l.keyword == "turn") {
      need(l, 1);
      s.kind = RouteStep::Kind::kTurn;
      s.heading = wrap_angle(l.v[0] * kDeg);
    } else if (l.keyword == "drive") {
      need(l, 3);
      if (l.v[2] < 0) fail(l.no, "'drive' duration must not be negative");
      s.kind = RouteStep::Kind::kDrive;
      s.v = l.v[0];
      s.w = l.v[1];
      s.seconds = l.v[2];
    } else if (l.keyword == "wait") {
      need(l, 1);
      if (l.v[0] < 0) fail(l.no, "'wait' duration must not be negative");
      s.kind = RouteStep::Kind::kWait;
      s.seconds = l.v[0];
    } else {
      fail(l.no, "unknown command " + quote_excerpt(l.keyword) +
                     " (expected speed, turn_rate, goto, turn, drive, wait, repeat or end)");
    }
    out->push_back(s);
  }

  std::string name_;
  std::vector<Line> lines_;
  double speed_ = 0.3;
  double turn_rate_ = 1.5;
};

// Speed that still allows stopping within `remaining` at deceleration `decel`.
double stopping_speed(double remaining, double decel) { return std::sqrt(2.0 * decel * std::max(0.0, remaining)); }

}  // namespace

Route parse_route(const std::string& text, const std::string& name) { return RouteParser(name).parse(text); }

Route load_route(const std::string& path) {
  TextLimits limits;  // a route is a list of steps
  limits.max_total_bytes = int64_t{64} << 20;
  try {
    return parse_route(read_text_file(path, limits), path);
  } catch (const TextInputError& e) {  // its message names the file (and line)
    throw RouteError(e.what());
  } catch (const std::bad_alloc&) {
    throw RouteError(path + ": out of memory reading it");
  }
}

RouteDriver::RouteDriver(Route route, const DriverParams& params) : route_(std::move(route)), p_(params) {}

const RouteStep* RouteDriver::current() const {
  return index_ < route_.steps.size() ? &route_.steps[index_] : nullptr;
}

double RouteDriver::nominal_seconds(const RouteStep& s, const Pose2D& pose) const {
  switch (s.kind) {
    case RouteStep::Kind::kGoto:
      return std::hypot(s.x - pose.x, s.y - pose.y) / s.speed + M_PI / s.turn_rate;
    case RouteStep::Kind::kTurn:
      return std::abs(angle_diff(s.heading, pose.theta)) / s.turn_rate;
    default:
      return s.seconds;
  }
}

bool RouteDriver::step_goto(const RouteStep& s, const Pose2D& pose, DriveCommand* c) {
  const double dx = s.x - pose.x, dy = s.y - pose.y;
  const double dist = std::hypot(dx, dy);
  if (dist < p_.goal_tolerance) return true;
  const double err = angle_diff(std::atan2(dy, dx), pose.theta);
  // Turn in place when far off the bearing; near the goal keep driving (a small lateral offset
  // swings the bearing a lot there) unless the goal is behind.
  const bool near = dist < p_.near_goal;
  if (!turning_ && std::abs(err) > p_.turn_in_place_angle && (!near || std::abs(err) > M_PI / 2)) turning_ = true;
  if (turning_ && std::abs(err) < p_.turn_done_angle) turning_ = false;
  if (turning_) {
    c->v = 0;
    c->w = std::copysign(std::min(s.turn_rate, std::max(p_.min_turn_rate, stopping_speed(std::abs(err), 4 * p_.decel))), err);
    return false;
  }
  const double v = std::max(p_.min_speed, std::min(s.speed, stopping_speed(dist - 0.5 * p_.goal_tolerance, p_.decel)));
  c->v = v * std::max(0.0, std::cos(err));
  c->w = std::clamp(p_.heading_gain * err, -s.turn_rate, s.turn_rate);
  return false;
}

bool RouteDriver::step_turn(const RouteStep& s, const Pose2D& pose, DriveCommand* c) {
  const double err = angle_diff(s.heading, pose.theta);
  if (std::abs(err) < p_.heading_tolerance) return true;
  c->v = 0;
  c->w = std::copysign(std::min(s.turn_rate, std::max(p_.min_turn_rate, stopping_speed(std::abs(err), 4 * p_.decel))), err);
  return false;
}

DriveCommand RouteDriver::update(int64_t utime, const Pose2D& pose) {
  DriveCommand c;
  while (index_ < route_.steps.size()) {
    const RouteStep& s = route_.steps[index_];
    if (!started_) {
      started_ = true;
      turning_ = false;
      step_start_ = utime;
      step_budget_s_ = nominal_seconds(s, pose);
    }
    c.step_index = static_cast<int>(index_);
    const double elapsed = (utime - step_start_) * 1e-6;
    bool finished = false;
    switch (s.kind) {
      case RouteStep::Kind::kGoto:
        finished = step_goto(s, pose, &c);
        break;
      case RouteStep::Kind::kTurn:
        finished = step_turn(s, pose, &c);
        break;
      case RouteStep::Kind::kDrive:
        finished = elapsed >= s.seconds;
        c.v = s.v;
        c.w = s.w;
        break;
      case RouteStep::Kind::kWait:
        finished = elapsed >= s.seconds;
        c.v = c.w = 0;
        break;
    }
    if (!finished) {
      if (elapsed > 2.0 * step_budget_s_ + p_.slack_s) {
        c = DriveCommand{};
        c.failed = true;
        c.step_index = static_cast<int>(index_);
        c.message = route_.name + ":" + std::to_string(s.line) + ": '" + s.text + "' made no progress for " +
                    std::to_string(static_cast<int>(elapsed)) + " s";
      }
      return c;
    }
    ++index_;
    started_ = false;
    c = DriveCommand{};
  }
  c.done = true;
  return c;
}

}  // namespace botlab
