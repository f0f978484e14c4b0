#include "tools/relations_error.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/text_input.hpp"

namespace botlab {

std::vector<Relation> parse_relations(const std::string& text, const std::string& name) {
  std::vector<Relation> out;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    double t1, t2, x, y, z, roll, pitch, yaw;
    if (!(s >> t1 >> t2 >> x >> y >> z >> roll >> pitch >> yaw))
      throw std::runtime_error(name + ":" + std::to_string(lineno) +
                               ": expected 8 numbers (t1 t2 x y z roll pitch yaw)");
    std::string extra;
    if (s >> extra) throw std::runtime_error(name + ":" + std::to_string(lineno) + ": more than 8 fields");
    if (!std::isfinite(t1) || !std::isfinite(t2) || !std::isfinite(x) || !std::isfinite(y) ||
        !std::isfinite(yaw))
      throw std::runtime_error(name + ":" + std::to_string(lineno) + ": non-finite value");
    Relation r;
    r.t1 = static_cast<int64_t>(std::llround(t1 * 1e6));
    r.t2 = static_cast<int64_t>(std::llround(t2 * 1e6));
    r.rel = {x, y, wrap_angle(yaw)};
    r.line = lineno;
    out.push_back(r);
  }
  return out;
}

std::vector<Relation> read_relations(const std::string& path) {
  TextLimits limits;  // a relations file is a line per relation
  limits.max_total_bytes = int64_t{256} << 20;
  try {
    return parse_relations(read_text_file(path, limits), path);
  } catch (const TextInputError& e) {  // its message names the file (and line)
    throw std::runtime_error(e.what());
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(path + ": out of memory reading it");
  }
}

bool trajectory_pose_at(const std::vector<TimedPose>& traj, int64_t t, const RelationsErrorParams& params,
                        Pose2D* out, bool* exact) {
  if (traj.empty()) return false;
  auto hi = std::lower_bound(traj.begin(), traj.end(), t,
                             [](const TimedPose& p, int64_t v) { return p.utime < v; });
  // The nearest pose within the tolerance wins.
  const TimedPose* nearest = nullptr;
  int64_t best = params.exact_tolerance_us + 1;
  if (hi != traj.end() && hi->utime - t < best) nearest = &*hi, best = hi->utime - t;
  if (hi != traj.begin() && t - (hi - 1)->utime < best) nearest = &*(hi - 1), best = t - (hi - 1)->utime;
  if (nearest) {
    *out = nearest->pose;
    *exact = true;
    return true;
  }
  if (hi == traj.end() || hi == traj.begin()) return false;
  const TimedPose& lo = *(hi - 1);
  if (hi->utime - lo.utime > params.max_interpolation_gap_us) return false;
  *out = interpolate_at(lo, *hi, t);
  *exact = false;
  return true;
}

RelationsError relations_error(std::vector<TimedPose> traj, const std::vector<Relation>& relations,
                               const RelationsErrorParams& params) {
  std::stable_sort(traj.begin(), traj.end(),
                   [](const TimedPose& a, const TimedPose& b) { return a.utime < b.utime; });
  RelationsError r;
  double st = 0, st2 = 0, sr = 0, sr2 = 0;
  for (const Relation& rel : relations) {
    Pose2D a, b;
    bool ea = false, eb = false;
    if (!trajectory_pose_at(traj, rel.t1, params, &a, &ea) || !trajectory_pose_at(traj, rel.t2, params, &b, &eb)) {
      ++r.missing;
      continue;
    }
    r.exact_stamps += ea + eb;
    r.interpolated_stamps += !ea + !eb;
    const Pose2D e = relative(rel.rel, relative(a, b));  // true^-1 (+) estimated
    const double et = std::hypot(e.x, e.y);
    const double er = std::fabs(rad2deg(e.theta));
    ++r.used;
    st += et, st2 += et * et, sr += er, sr2 += er * er;
    r.trans_max_m = std::max(r.trans_max_m, et);
    r.rot_max_deg = std::max(r.rot_max_deg, er);
  }
  if (r.used > 0) {
    const double n = r.used;
    r.trans_mean_m = st / n;
    r.rot_mean_deg = sr / n;
    r.trans_std_m = std::sqrt(std::max(0.0, st2 / n - r.trans_mean_m * r.trans_mean_m));
    r.rot_std_deg = std::sqrt(std::max(0.0, sr2 / n - r.rot_mean_deg * r.rot_mean_deg));
  }
  return r;
}

}  // namespace botlab
