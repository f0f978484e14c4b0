#include "tools/carmen_log.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>

namespace botlab {
namespace {

std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> w;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t j = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > j) w.push_back(line.substr(j, i - j));
  }
  return w;
}

constexpr int kMaxBeams = 100000;
constexpr double kMaxMagnitude = 1e30;      // any field: floats hold it
constexpr double kMaxTimeSeconds = 1e11;    // 3,000 years

// Reads the numeric fields of a line in order; the first failure is kept as the error.
class Fields {
 public:
  explicit Fields(const std::vector<std::string>& w) : w_(w) {}
  double number(const char* what) {
    if (!ok()) return 0.0;
    if (next_ >= w_.size()) {
      error_ = "line too short: " + std::string(what) + " (field " + std::to_string(next_ + 1) + ") is missing";
      return 0.0;
    }
    const std::string& s = w_[next_];
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
      error_ = std::string(what) + " (field " + std::to_string(next_ + 1) + ") is not a number: '" + s + "'";
      return 0.0;
    }
    if (std::abs(v) > kMaxMagnitude) {  // beyond float (ranges and poses become floats)
      error_ = std::string(what) + " (field " + std::to_string(next_ + 1) + ") is out of range: '" + s + "'";
      return 0.0;
    }
    ++next_;
    return v;
  }
  // A time in seconds that utime (int64 microseconds) holds with room for beam offsets.
  double time(const char* what) {
    const double v = number(what);
    if (ok() && std::abs(v) > kMaxTimeSeconds) {
      error_ = std::string(what) + " (field " + std::to_string(next_) + ") is not a time: '" + w_[next_ - 1] + "'";
      return 0.0;
    }
    return v;
  }
  int count(const char* what, int max) {
    const double v = number(what);
    if (ok() && (v < 0 || v > max || v != std::floor(v))) {
      error_ = std::string(what) + " (field " + std::to_string(next_) + ") is not a count: '" + w_[next_ - 1] + "'";
      return 0;
    }
    return static_cast<int>(v);
  }
  void skip(const char* what) {
    if (!ok()) return;
    if (next_ >= w_.size()) {
      error_ = "line too short: " + std::string(what) + " (field " + std::to_string(next_ + 1) + ") is missing";
      return;
    }
    ++next_;
  }
  Pose2D pose(const char* what) {
    const std::string s(what);
    const double x = number((s + " x").c_str()), y = number((s + " y").c_str());
    const double t = number((s + " theta").c_str());
    return {x, y, wrap_angle(t)};
  }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

 private:
  const std::vector<std::string>& w_;
  size_t next_ = 1;  // field 0 is the message name
  std::string error_;
};

void parse_odom(Fields& f, CarmenOdom* o) {
  o->pose = f.pose("pose");
  f.number("tv");
  f.number("rv");
  f.number("accel");
  o->time = f.time("timestamp");
}

void parse_flaser(Fields& f, const CarmenParseParams& p, CarmenLaser* l) {
  const int n = f.count("num_readings", kMaxBeams);
  l->ranges.resize(n);
  for (int i = 0; i < n && f.ok(); ++i) l->ranges[i] = static_cast<float>(f.number("range"));
  l->laser_pose = f.pose("laser pose");
  l->odom_pose = f.pose("odometry pose");
  l->time = f.time("timestamp");
  l->start_angle = p.flaser_start_rad;
  l->angular_resolution = n > 0 ? p.flaser_fov_rad / n : 0.0;
}

void parse_robotlaser(Fields& f, CarmenLaser* l) {
  f.number("laser_type");
  l->start_angle = f.number("start_angle");
  f.number("field_of_view");
  l->angular_resolution = f.number("angular_resolution");
  l->max_range = f.number("maximum_range");
  f.number("accuracy");
  f.number("remission_mode");
  const int n = f.count("num_readings", kMaxBeams);
  l->ranges.resize(n);
  for (int i = 0; i < n && f.ok(); ++i) l->ranges[i] = static_cast<float>(f.number("range"));
  const int m = f.count("num_remissions", kMaxBeams);
  l->remissions.resize(m);
  for (int i = 0; i < m && f.ok(); ++i) l->remissions[i] = static_cast<float>(f.number("remission"));
  l->laser_pose = f.pose("laser pose");
  l->odom_pose = f.pose("robot pose");
  f.number("tv");
  f.number("rv");
  f.number("forward_safety_dist");
  f.number("side_safety_dist");
  f.number("turn_axis");
  l->time = f.time("timestamp");
}

// Message names of CARMEN logs that carry nothing the importer uses.
const std::set<std::string>& ignored_names() {
  static const std::set<std::string> s = {"PARAM", "SYNC", "NEFF", "TRUEPOS", "RLASER", "LASER3", "LASER4",
                                          "RAWLASER1", "RAWLASER2", "RAWLASER3", "RAWLASER4", "ROBOTLASER2",
                                          "REMISSIONFLASER", "REMISSIONRLASER", "GPSNMEA", "GPSGGA", "GPSRMC",
                                          "SONAR", "BUMPER", "SCANMARK", "POSITIONLASER", "VERSION", "IMU",
                                          "FLASER_RAW", "BASEVELOCITY"};
  return s;
}

}  // namespace

CarmenLine parse_carmen_line(const std::string& line, const CarmenParseParams& params) {
  CarmenLine out;
  const std::vector<std::string> w = split_words(line);
  if (w.empty() || w[0][0] == '#') {
    out.kind = CarmenLineKind::kIgnored;
    out.name = w.empty() ? "" : "#";
    return out;
  }
  out.name = w[0];
  Fields f(w);
  if (out.name == "ODOM") {
    out.kind = CarmenLineKind::kOdom;
    parse_odom(f, &out.odom);
  } else if (out.name == "FLASER") {
    out.kind = CarmenLineKind::kLaser;
    parse_flaser(f, params, &out.laser);
  } else if (out.name == "ROBOTLASER1") {
    out.kind = CarmenLineKind::kLaser;
    parse_robotlaser(f, &out.laser);
  } else {
    out.kind = ignored_names().count(out.name) ? CarmenLineKind::kIgnored : CarmenLineKind::kUnknown;
    return out;
  }
  f.skip("hostname");
  f.number("logger_timestamp");
  if (!f.ok()) {
    out.kind = CarmenLineKind::kBad;
    out.error = out.name + ": " + f.error();
  }
  return out;
}

}  // namespace botlab
