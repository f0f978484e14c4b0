#pragma once
// botlab's A* test cases: a .map plus a *_poses.txt each. A poses file is
//   line 1: N (the number of pairs)
//   then N lines: start_x start_y goal_x goal_y should_exist   (should_exist is 0 or 1)
// Real files can be malformed (botlab's convex_poses.txt has a line of four numbers). A bad line is
// reported as "file:line: what is wrong" and skipped -- never merged with the next line -- and the
// other pairs are still read; a header that does not match the number of pairs is reported too.
#include <stdexcept>
#include <string>
#include <vector>

namespace botlab {

struct AStarQuery {
  double start_x = 0.0, start_y = 0.0;
  double goal_x = 0.0, goal_y = 0.0;
  bool should_exist = false;
  int line = 0;  // 1-based line in the poses file
};

struct PosesFile {
  std::vector<AStarQuery> queries;
  std::vector<std::string> problems;  // "file:line: ..." for each skipped line or mismatch
  int declared_count = -1;            // N from the header, -1 when unreadable
};

class PosesFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses poses text; `name` is used in the problems. Never throws.
PosesFile parse_poses(const std::string& text, const std::string& name);
// Reads a poses file; throws PosesFileError when it cannot be read.
PosesFile read_poses_file(const std::string& path);

struct AStarCaseFiles {
  std::string name;        // "maze"
  std::string map_path;    // DIR/maze.map
  std::string poses_path;  // DIR/maze_poses.txt
};

// Every NAME.map with a NAME_poses.txt beside it in dir, sorted by name. Throws PosesFileError when
// dir is not a readable directory.
std::vector<AStarCaseFiles> find_cases(const std::string& dir);

}  // namespace botlab
