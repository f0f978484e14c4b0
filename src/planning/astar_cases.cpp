#include "planning/astar_cases.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <new>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/text_input.hpp"

namespace botlab {

namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string f; in >> f;) out.push_back(f);
  return out;
}

bool parse_double(const std::string& s, double* v) {
  errno = 0;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size() && !s.empty() && std::isfinite(*v);
}

std::string where(const std::string& name, int line) { return name + ":" + std::to_string(line) + ": "; }

}  // namespace

// More pairs than any test file needs: a larger count is a corrupt header (and would not fit an int).
constexpr double kMaxPairs = 1e6;

PosesFile parse_poses(const std::string& text, const std::string& name) {
  PosesFile out;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  int data_lines = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::vector<std::string> f = split_fields(line);
    if (f.empty()) continue;  // blank lines carry nothing
    if (!header_seen) {
      header_seen = true;
      double n = 0.0;
      if (f.size() != 1 || !parse_double(f[0], &n) || n < 0 || n != std::floor(n)) {
        out.problems.push_back(where(name, line_no) + "expected the number of pairs, found '" + line + "'");
      } else if (n > kMaxPairs) {
        out.problems.push_back(where(name, line_no) + "pair count " + f[0] + " exceeds the limit of " +
                               std::to_string(kMaxPairs));
      } else {
        out.declared_count = static_cast<int>(n);
      }
      continue;
    }
    ++data_lines;
    if (f.size() != 5) {
      out.problems.push_back(where(name, line_no) + "expected 5 numbers (start_x start_y goal_x goal_y should_exist), found " +
                             std::to_string(f.size()) + ": '" + line + "'; pair skipped");
      continue;
    }
    double v[5];
    bool ok = true;
    for (int k = 0; k < 5 && ok; ++k) ok = parse_double(f[k], &v[k]);
    if (!ok) {
      out.problems.push_back(where(name, line_no) + "non-numeric field in '" + line + "'; pair skipped");
      continue;
    }
    if (v[4] != 0.0 && v[4] != 1.0) {
      out.problems.push_back(where(name, line_no) + "should_exist must be 0 or 1, found '" + f[4] + "'; pair skipped");
      continue;
    }
    AStarQuery q;
    q.start_x = v[0], q.start_y = v[1], q.goal_x = v[2], q.goal_y = v[3];
    q.should_exist = v[4] == 1.0;
    q.line = line_no;
    out.queries.push_back(q);
  }
  if (!header_seen) out.problems.push_back(name + ":1: empty file");
  if (out.declared_count >= 0 && out.declared_count != data_lines) {
    out.problems.push_back(where(name, 1) + "declares " + std::to_string(out.declared_count) + " pairs, found " +
                           std::to_string(data_lines) + " lines");
  }
  return out;
}

PosesFile read_poses_file(const std::string& path) {
  TextLimits limits;  // a poses file is a few pairs a line
  limits.max_total_bytes = int64_t{64} << 20;
  try {
    return parse_poses(read_text_file(path, limits), path);
  } catch (const TextInputError& e) {  // its message names the file (and line)
    throw PosesFileError(e.what());
  } catch (const std::bad_alloc&) {
    throw PosesFileError(path + ": out of memory reading it");
  }
}

std::vector<AStarCaseFiles> find_cases(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw PosesFileError(dir + ": not a directory");
  std::vector<AStarCaseFiles> out;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const fs::path p = e.path();
    if (p.extension() != ".map") continue;
    const fs::path poses = p.parent_path() / (p.stem().string() + "_poses.txt");
    if (!fs::exists(poses, ec)) continue;
    out.push_back({p.stem().string(), p.string(), poses.string()});
  }
  if (ec) throw PosesFileError(dir + ": " + ec.message());
  std::sort(out.begin(), out.end(), [](const AStarCaseFiles& a, const AStarCaseFiles& b) { return a.name < b.name; });
  return out;
}

}  // namespace botlab
